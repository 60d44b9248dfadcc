// SPDX-License-Identifier: MIT
// The size-effect study on the CUDA backend: the same source as main.cpp, compiled by nvcc.
#include "main.cpp"
