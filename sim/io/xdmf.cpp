#include "io/xdmf.hpp"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numeric>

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
      "    <Grid Name=\"channel\" GridType=\"Uniform\">\n"
      "     <Topology TopologyType=\"Quadrilateral\" NumberOfElements=\"{0}\">\n"
      "      <DataItem Dimensions=\"{0} 4\" NumberType=\"Int\" Format=\"XML\">{1}</DataItem>\n     </Topology>\n"
      "     <Geometry GeometryType=\"XYZ\">\n"
      "      <DataItem Dimensions=\"{2} 3\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">{3}</DataItem>\n"
      "     </Geometry>\n    </Grid>\n",
      quads, connectivity, 4 * quads, corners);
}

//! One block of points: `group`'s positions in `file`, one vertex cell each, and `attributes`.
std::string points_grid(const std::string& name, const std::string& file, const std::string& group, std::size_t count,
                        const std::string& vertices, const std::vector<std::pair<const char*, bool>>& attributes) {
  auto item = [&](const std::string& source, std::size_t columns, const char* type) {
    return fmt::format("<DataItem Dimensions=\"{}{}\" NumberType=\"{}\" Precision=\"8\" Format=\"HDF\">{}</DataItem>",
                       count, columns > 1 ? fmt::format(" {}", columns) : "", type, source);
  };
  std::string xml = fmt::format("    <Grid Name=\"{}\" GridType=\"Uniform\">\n", name);
  xml += fmt::format("     <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" NodesPerElement=\"1\">{}</Topology>\n",
                     count, item(vertices + ":/" + name, 1, "Int"));
  xml += fmt::format("     <Geometry GeometryType=\"XYZ\">{}</Geometry>\n", item(file + ":" + group + "/position", 3, "Float"));
  for (const auto& [attribute, vector] : attributes)
    xml += fmt::format("     <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Node\">{}</Attribute>\n", attribute,
                       vector ? "Vector" : "Scalar",
                       item(file + ":" + group + "/" + attribute, vector ? 3 : 1,
                            std::string(attribute) == "id" ? "Int" : "Float"));
  return xml + "    </Grid>\n";
}

void write_vertices(const std::string& path, const XdmfGrains& grains) {
  auto f = h5::File::create(path);
  for (const auto& [name, count] : {std::pair{"/grains", grains.mobile}, std::pair{"/base_grains", grains.base}}) {
    std::vector<std::int64_t> vertex(count);
    std::iota(vertex.begin(), vertex.end(), std::int64_t{0});
    f.write(name, "1 (point index of each vertex cell)", vertex);
  }
  f.commit();
}

}  // namespace

std::string xdmf_vertices_path(const std::string& path) {
  return std::filesystem::path(path).replace_extension(".vertices.h5").string();
}

void write_xdmf(const std::string& path, const std::vector<XdmfEntry>& entries, const XdmfGrains& grains,
                const XdmfChannel& channel) {
  const std::string vertices_path = xdmf_vertices_path(path);
  write_vertices(vertices_path, grains);
  const std::string vertices = std::filesystem::path(vertices_path).filename().string();
  std::string xml =
      "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
      "  <Grid Name=\"run\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const auto& e : entries) {
    xml += fmt::format("   <Grid Name=\"{}\" GridType=\"Collection\" CollectionType=\"Spatial\">\n    <Time Value=\"{}\"/>\n",
                       e.file, e.time);
    xml += points_grid("grains", e.file, "/grains", grains.mobile, vertices,
                       {{"id", false}, {"diameter", false}, {"velocity", true}, {"angular_velocity", true}});
    if (grains.base > 0) xml += points_grid("base_grains", e.file, "/base_grains", grains.base, vertices, {{"diameter", false}});
    xml += channel_grid(channel) + "   </Grid>\n";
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
