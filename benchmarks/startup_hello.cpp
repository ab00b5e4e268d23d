// The baseline of the start-up benchmark: a C++ hello world, built like marsatt (the same
// compiler, flags and C++ runtime). Built a second time linked to Open MPI, for what loading MPI costs.
#include <iostream>

int main() { std::cout << "hello, world\n"; }
