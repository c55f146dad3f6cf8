# sources of core/smoothing
