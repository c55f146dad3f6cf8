# C API: filled in by the capi work
