// The paper's rock (section 4.3: rho 2261 kg/m^3, E 17.83 GPa, nu 0.271, sigma_c 106 MPa,
// sigma_t 5 MPa) as a case file's [[material]] table named "rock", for unit tests that write
// their own cases; the test adds its switches (damage, rate_dependent, ...) on the next lines.
#pragma once

namespace blastsph::test {

inline constexpr const char* kPaperRockTable =
    "[[material]]\n"
    "name = \"rock\"\n"
    "type = \"rock\"\n"
    "rho0 = 2261.0\n"
    "E = 17.83e9\n"
    "nu = 0.271\n"
    "sigma_c = 106e6\n"
    "sigma_t = 5e6\n";

}  // namespace blastsph::test
