// STEP and IGES without OpenCASCADE (FACETRAY_WITH_OCCT off, or OpenCASCADE not found): a clear refusal.
#include "geometry/cad_import.hpp"
#include "tables/input_error.hpp"

namespace facetray {

bool cad_import_available() { return false; }

RawMesh read_cad(const std::filesystem::path& path, const CadTessellation&, double, const std::string&,
                 CadReport*) {
  throw InputError(located(path.string(), 0,
                           "this facetray was built without OpenCASCADE; STEP/IGES need it (Debian: "
                           "libocct-data-exchange-dev libocct-modeling-algorithms-dev libocct-modeling-data-dev "
                           "libocct-foundation-dev libocct-ocaf-dev libocct-visualization-dev; then reconfigure "
                           "with -DFACETRAY_WITH_OCCT=ON), or convert the file to OBJ, STL or glTF"));
}

}  // namespace facetray
