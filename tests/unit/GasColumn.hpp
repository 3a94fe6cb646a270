// A 1D ideal-gas column for unit tests of the integrator: [0, 1] m, unit density and pressure,
// gamma 1.4, spacing 0.01 m, h = 1.5 dx, free ends; `numerics` is the case's [numerics] table body.
#pragma once
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "../support/CaseFile.hpp"
#include "io/CaseSpec.hpp"

namespace blastsph::test {

inline CaseSpec gasColumn(const std::string& name, const std::string& numerics) {
    const std::string file = ::testing::TempDir() + "/" + name + ".toml";
    std::ofstream(file) << R"([case]
dimension = 1
end_time = 1.0

[[material]]
name = "gas"
type = "ideal_gas"
gamma = 1.4
rho0 = 1.0

[[region]]
material = "gas"
spacing = 0.01
h_factor = 1.5
pressure = 1.0
shape = { type = "segment", min = 0.0, max = 1.0 }

[numerics]
)" << numerics;
    return readCaseAndRemove(file);
}

}  // namespace blastsph::test
