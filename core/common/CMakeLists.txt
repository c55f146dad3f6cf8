# sources of core/common
