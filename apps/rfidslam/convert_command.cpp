// `rfidslam convert IN OUT`: converts a pose graph between formats, chosen by extension
// (.g2o, .graph = TORO, .txt = GTSAM for reading only). The output is written atomically:
// on any error nothing is left at OUT.
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "command.hpp"
#include "rfidslam/io/graph_io.hpp"

namespace rfidslam::app {
namespace {

io::GraphFormat output_format(const std::filesystem::path& out) {
  const auto format = io::graph_format_from_extension(out);
  if (!format) throw UsageError("convert: " + out.string() + ": use .g2o or .graph (TORO)");
  if (*format == io::GraphFormat::kGtsam) {
    throw UsageError("convert: " + out.string() + ": GTSAM's text format is read only");
  }
  return *format;
}

void convert(const std::filesystem::path& in, const std::filesystem::path& out) {
  const io::GraphFormat format = output_format(out);
  const graph::PoseGraph graph = io::read_graph(in);
  io::write_graph(out, graph, format);
  const nlohmann::ordered_json summary{{"in", in.string()},
                                       {"out", out.string()},
                                       {"vertices", graph.vertex_count()},
                                       {"edges", graph.edge_count()}};
  std::cout << summary.dump() << '\n';
}

void add_convert_command(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("convert", "Convert a pose graph between g2o and TORO");
  auto in = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  cmd->add_option("in", *in, "input graph (.g2o, .graph, .txt)")->required();
  cmd->add_option("out", *out, "output graph (.g2o or .graph)")->required();
  cmd->callback([in, out] { convert(*in, *out); });
}

RFIDSLAM_REGISTER_COMMAND("", add_convert_command);

}  // namespace
}  // namespace rfidslam::app
