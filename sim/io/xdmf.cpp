#include "io/xdmf.hpp"

#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "io/hdf5_file.hpp"

namespace flatchute {

namespace {

//! The base and side walls as quadrilaterals, their corners inline (D).
std::string channel_grid(const XdmfChannel& c) {
  const double L = c.length, W = c.width, H = c.height;
  std::string corners = fmt::format("0 0 0  {} 0 0  {} {} 0  0 {} 0", L, L, W, W);
  int quads = 1;
  if (c.side_walls) {
    corners += fmt::format("  0 0 0  {} 0 0  {} 0 {}  0 0 {}  0 {} 0  {} {} 0  {} {} {}  0 {} {}", L, L, H, H, W, L, W, L,
                           W, H, W, H);
    quads = 3;
  }
  std::string connectivity;
  for (int k = 0; k < 4 * quads; ++k) connectivity += fmt::format("{}{}", k ? " " : "", k);
  return fmt::format(
      "  <Grid Name=\"channel\" GridType=\"Uniform\">\n"
      "   <Topology TopologyType=\"Quadrilateral\" NumberOfElements=\"{0}\">\n"
      "    <DataItem Dimensions=\"{0} 4\" NumberType=\"Int\" Format=\"XML\">{1}</DataItem>\n   </Topology>\n"
      "   <Geometry GeometryType=\"XYZ\">\n"
      "    <DataItem Dimensions=\"{2} 3\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">{3}</DataItem>\n"
      "   </Geometry>\n  </Grid>\n",
      quads, connectivity, 4 * quads, corners);
}

}  // namespace

void write_xdmf(const std::string& path, const std::vector<XdmfEntry>& entries, const XdmfChannel& channel) {
  std::string xml =
      "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
      "  <Grid Name=\"grains\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& e : entries) {
    auto item = [&](const char* dataset, bool vector, const char* type = "Float") {
      return fmt::format("<DataItem Dimensions=\"{}{}\" NumberType=\"{}\" Precision=\"8\" Format=\"HDF\">{}:{}</DataItem>",
                         e.grains, vector ? " 3" : "", type, e.file, dataset);
    };
    xml += fmt::format("   <Grid Name=\"{}\" GridType=\"Uniform\">\n    <Time Value=\"{}\"/>\n", e.file, e.time);
    xml += fmt::format("    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\"/>\n", e.grains);
    xml += fmt::format("    <Geometry GeometryType=\"XYZ\">{}</Geometry>\n", item("/grains/position", true));
    xml += fmt::format("    <Attribute Name=\"id\" AttributeType=\"Scalar\" Center=\"Node\">{}</Attribute>\n",
                       item("/grains/id", false, "Int"));
    xml += fmt::format("    <Attribute Name=\"diameter\" AttributeType=\"Scalar\" Center=\"Node\">{}</Attribute>\n",
                       item("/grains/diameter", false));
    xml += fmt::format("    <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">{}</Attribute>\n",
                       item("/grains/velocity", true));
    xml += fmt::format(
        "    <Attribute Name=\"angular_velocity\" AttributeType=\"Vector\" Center=\"Node\">{}</Attribute>\n",
        item("/grains/angular_velocity", true));
    xml += "   </Grid>\n";
  }
  xml += "  </Grid>\n" + channel_grid(channel) + " </Domain>\n</Xdmf>\n";
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << xml;
    if (!out.flush()) throw h5::Error(fmt::format("cannot write '{}'", tmp));
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace flatchute
