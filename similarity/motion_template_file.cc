#include "similarity/motion_template_file.h"

#include "core/io/json_util.h"

namespace mocap {
namespace {

nlohmann::json Rows(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index t = 0; t < m.rows(); ++t) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index i = 0; i < m.cols(); ++i) row.push_back(m(t, i));
    rows.push_back(std::move(row));
  }
  return rows;
}

Eigen::MatrixXd ReadRows(const JsonCursor& c, bool binary) {
  const std::size_t n = c.Size();
  if (n == 0) c.Fail("a template needs at least one frame");
  Eigen::MatrixXd m(n, kNumRelationalFeatures);
  for (std::size_t t = 0; t < n; ++t) {
    const Eigen::VectorXd row = c[t].Vector(kNumRelationalFeatures);
    for (int i = 0; i < kNumRelationalFeatures; ++i) {
      if (row(i) < 0 || row(i) > 1 || (binary && row(i) != 0 && row(i) != 1))
        c[t][i].Fail(binary ? "a weight is 0 or 1" : "a value lies in [0, 1]");
      m(t, i) = row(i);
    }
  }
  return m;
}

}  // namespace

nlohmann::json MotionTemplateToJson(const NamedMotionTemplate& t) {
  nlohmann::json features = nlohmann::json::array();
  for (const RelationalFeatureDef& d : RelationalFeatureTable()) features.push_back(d.name);
  const MotionTemplate& m = t.motion_template;
  return {{"format", "mocap-template/1"},
          {"name", t.name},
          {"frame_rate_hz", m.frame_rate_hz},
          {"examples", t.examples},
          {"features", features},
          {"values", Rows(m.values)},
          {"spread", Rows(m.spread)},
          {"weights", Rows(m.weights)}};
}

NamedMotionTemplate MotionTemplateFromJson(const nlohmann::json& json, const std::string& source) {
  const JsonCursor root(json, source);
  if (root["format"].String() != "mocap-template/1")
    root["format"].Fail("expected \"mocap-template/1\", got \"" + root["format"].String() + "\"");
  NamedMotionTemplate t;
  t.name = root["name"].String();
  for (std::size_t k = 0; k < root["examples"].Size(); ++k)
    t.examples.push_back(root["examples"][k].String());
  const JsonCursor features = root["features"];
  if (features.Size() != static_cast<std::size_t>(kNumRelationalFeatures))
    features.Fail("expected the " + std::to_string(kNumRelationalFeatures) + " relational features");
  for (int i = 0; i < kNumRelationalFeatures; ++i)
    if (features[i].String() != RelationalFeatureTable()[i].name)
      features[i].Fail(std::string("expected \"") + RelationalFeatureTable()[i].name + "\"");
  MotionTemplate& m = t.motion_template;
  m.frame_rate_hz = root["frame_rate_hz"].Double();
  if (!(m.frame_rate_hz > 0)) root["frame_rate_hz"].Fail("the rate is positive");
  m.values = ReadRows(root["values"], false);
  m.spread = ReadRows(root["spread"], false);
  m.weights = ReadRows(root["weights"], true);
  if (m.spread.rows() != m.values.rows() || m.weights.rows() != m.values.rows())
    root.Fail("values, spread and weights have different numbers of frames");
  m.num_examples = static_cast<int>(t.examples.size());
  return t;
}

}  // namespace mocap
