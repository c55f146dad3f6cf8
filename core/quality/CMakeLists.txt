# sources of core/quality
