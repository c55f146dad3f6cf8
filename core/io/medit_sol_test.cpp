#include "io/io_test_util.hpp"
