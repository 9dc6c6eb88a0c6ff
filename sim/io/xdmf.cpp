#include "io/xdmf.hpp"

#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "io/hdf5_file.hpp"

namespace flatchute {

void write_xdmf(const std::string& path, const std::vector<XdmfEntry>& entries) {
  std::string xml =
      "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
      "  <Grid Name=\"grains\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& e : entries) {
    auto item = [&](const char* dataset, bool vector) {
      return fmt::format("<DataItem Dimensions=\"{}{}\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">{}:{}</DataItem>",
                         e.grains, vector ? " 3" : "", e.file, dataset);
    };
    xml += fmt::format("   <Grid Name=\"{}\" GridType=\"Uniform\">\n    <Time Value=\"{}\"/>\n", e.file, e.time);
    xml += fmt::format("    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\"/>\n", e.grains);
    xml += fmt::format("    <Geometry GeometryType=\"XYZ\">{}</Geometry>\n", item("/grains/position", true));
    xml += fmt::format("    <Attribute Name=\"diameter\" AttributeType=\"Scalar\" Center=\"Node\">{}</Attribute>\n",
                       item("/grains/diameter", false));
    xml += fmt::format("    <Attribute Name=\"velocity\" AttributeType=\"Vector\" Center=\"Node\">{}</Attribute>\n",
                       item("/grains/velocity", true));
    xml += fmt::format(
        "    <Attribute Name=\"angular_velocity\" AttributeType=\"Vector\" Center=\"Node\">{}</Attribute>\n",
        item("/grains/angular_velocity", true));
    xml += "   </Grid>\n";
  }
  xml += "  </Grid>\n </Domain>\n</Xdmf>\n";
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << xml;
    if (!out.flush()) throw h5::Error(fmt::format("cannot write '{}'", tmp));
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace flatchute
