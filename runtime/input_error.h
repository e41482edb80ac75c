#pragma once
// jali::InputError, the error for bad user input at configuration and load time. Defined in
// net (the lowest layer that throws it, which must not include runtime); runtime code includes
// it from here.
#include "net/input_error.h"
