#pragma once
// videt.ReliefModel's C++ side: a built relief, shared with what explores it (haptics.cpp).
#include <memory>

#include "bindings.hpp"
#include "videt/relief/relief_model.hpp"

namespace videt::python {

struct PyRelief {
    std::shared_ptr<const relief::ReliefModel> model;
};

}  // namespace videt::python
