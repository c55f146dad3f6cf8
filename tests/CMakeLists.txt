# cross-module tests
