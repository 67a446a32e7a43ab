#pragma once
// The heap allocations of the whole test program so far (every operator new), for tests that
// prove a frame allocates nothing. A program that uses it links tests/allocation_count.cpp,
// which replaces the global operator new and delete.
namespace videt::test {
long allocations();
}
