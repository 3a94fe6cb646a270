// Material parameters are plain structs; see Material.hpp.
#include "material/Material.hpp"
