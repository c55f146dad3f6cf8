# sources of core/topology
