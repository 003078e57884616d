// Gmsh 2.2 and 4.1 ASCII meshes with their physical groups.
#include "formats/gmsh_mesh.hpp"
#include "fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const myofem::fuzz::FuzzFile f(myofem::fuzz::as_text(data, size), "mesh", ".msh");
  myofem::fuzz::expect_clean_refusal(f.path(), [&] { myofem::io::read_gmsh_labelled(f.path()); });
  return 0;
}
