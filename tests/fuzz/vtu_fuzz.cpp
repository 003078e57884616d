// VTK XML unstructured grids (ASCII), with region labels.
#include "formats/vtu_mesh.hpp"
#include "fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const myofem::fuzz::FuzzFile f(myofem::fuzz::as_text(data, size), "mesh", ".vtu");
  myofem::fuzz::expect_clean_refusal(f.path(), [&] { myofem::io::read_vtu(f.path()); });
  return 0;
}
