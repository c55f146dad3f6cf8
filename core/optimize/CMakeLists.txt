# sources of core/optimize
