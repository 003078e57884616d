// TetGen .node + .ele: the input is the .node text, a line "#ele", then the .ele text (a
// comment line to TetGen, so a seed is two real files joined).
#include "formats/tetgen_mesh.hpp"
#include "fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text = myofem::fuzz::as_text(data, size);
  const size_t cut = text.find("\n#ele\n");
  const std::string_view node = text.substr(0, cut);
  const std::string_view ele = cut == std::string_view::npos ? "" : text.substr(cut + 6);
  const myofem::fuzz::FuzzFile n(node, "mesh", ".node"), e(ele, "mesh", ".ele");
  const std::string base = myofem::fuzz::fuzz_path("mesh", "");
  myofem::fuzz::expect_clean_refusal(base, [&] { myofem::io::read_tetgen(base); });
  return 0;
}
