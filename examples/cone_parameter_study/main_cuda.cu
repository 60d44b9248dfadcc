// SPDX-License-Identifier: MIT
// The cone parameter study on the CUDA backend: the same source as main.cpp, compiled by nvcc.
#include "main.cpp"
