#include "io/field_checks.h"

#include "common/error.h"

#include <cmath>

namespace evomesh {

void check_element_field(const CellField& field, std::size_t n_elements, const std::string& file) {
  if (field.components < 1 || field.components > 3)
    throw InputError(file, 0, "element field '" + field.name + "' has " + std::to_string(field.components) + " components (1 to 3 are carried)");
  const std::size_t expected = n_elements * static_cast<std::size_t>(field.components);
  if (field.values.size() != expected)
    throw InputError(file, 0, "element field '" + field.name + "' has " + std::to_string(field.values.size()) + " values for " +
                                  std::to_string(n_elements) + " elements of " + std::to_string(field.components) + " components");
  for (std::size_t i = 0; i < field.values.size(); ++i)
    if (!std::isfinite(field.values[i]))
      throw InputError(file, 0, "element field '" + field.name + "' is not finite at element " +
                                    std::to_string(i / static_cast<std::size_t>(field.components) + 1));
}

}  // namespace evomesh
