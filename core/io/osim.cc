#include "core/io/osim.h"

#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string_view>

#include <tinyxml2.h>

#include "core/error.h"
#include "core/io/file_util.h"
#include "core/io/text_tokens.h"

namespace mocap {

namespace {

using tinyxml2::XMLElement;

// A reader's view of one document: every error names the file and the line of the element.
class OsimReader {
 public:
  explicit OsimReader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void Fail(const XMLElement* e, const std::string& place, const std::string& message) const {
    throw Error(source_, "line " + std::to_string(e->GetLineNum()) + ": " + place, message);
  }

  const XMLElement* Child(const XMLElement* e, const char* name, const std::string& place) const {
    const XMLElement* c = e->FirstChildElement(name);
    if (!c) Fail(e, place, std::string("missing <") + name + ">");
    return c;
  }

  std::string Text(const XMLElement* e) const {
    const char* t = e->GetText();
    return t ? std::string(TrimWhitespace(t)) : std::string();
  }

  std::vector<double> Numbers(const XMLElement* e, const std::string& place, int expected = -1) const {
    std::vector<double> out;
    const std::string text = Text(e);
    for (std::string_view token : SplitWhitespace(text)) {
      double v = 0;
      if (!ParseFiniteDouble(token, &v))
        Fail(e, place, "<" + std::string(e->Name()) + ">: not a number: '" + std::string(token) + "'");
      out.push_back(v);
    }
    if (expected >= 0 && static_cast<int>(out.size()) != expected) {
      Fail(e, place,
           "<" + std::string(e->Name()) + ">: expected " + std::to_string(expected) + " numbers, found " +
               std::to_string(out.size()));
    }
    return out;
  }

  Eigen::Vector3d Vector3(const XMLElement* e, const std::string& place) const {
    const std::vector<double> v = Numbers(e, place, 3);
    return {v[0], v[1], v[2]};
  }

  double Number(const XMLElement* e, const std::string& place) const { return Numbers(e, place, 1)[0]; }

  bool Bool(const XMLElement* e, const std::string& place) const {
    const std::string t = Text(e);
    if (t == "true") return true;
    if (t == "false") return false;
    Fail(e, place, "<" + std::string(e->Name()) + ">: expected true or false, found '" + t + "'");
  }

  // An element's <apply> (true when absent: OpenSim's default).
  bool Applied(const XMLElement* e, const std::string& place) const {
    const XMLElement* apply = e->FirstChildElement("apply");
    return apply ? Bool(apply, place) : true;
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

void Parse(const std::string& xml, const std::string& source, tinyxml2::XMLDocument* doc) {
  // tinyxml2 places an empty document at line 0.
  if (xml.find_first_not_of(" \t\r\n") == std::string::npos)
    throw Error(source, "line 1", "empty file (expected an OpenSim XML document)");
  if (doc->Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) {
    throw Error(source, "line " + std::to_string(doc->ErrorLineNum()),
                std::string("not XML: ") + doc->ErrorName());
  }
}

// The element `name` under the document's root, or mocap::Error("expected an <OpenSimDocument> with EXPECTED").
const XMLElement* TopElement(const std::string& xml, const std::string& source, tinyxml2::XMLDocument* doc,
                             const char* name, const char* expected) {
  Parse(xml, source, doc);
  const XMLElement* root = doc->RootElement();
  const XMLElement* e = root ? root->FirstChildElement(name) : nullptr;
  if (!e) throw Error(source, "", std::string("expected an <OpenSimDocument> with ") + expected);
  return e;
}

std::vector<const XMLElement*> Elements(const XMLElement* parent) {
  std::vector<const XMLElement*> out;
  for (const XMLElement* e = parent ? parent->FirstChildElement() : nullptr; e; e = e->NextSiblingElement()) {
    out.push_back(e);
  }
  return out;
}

// The objects of a set (<BodySet><objects>...</objects></BodySet>); none when the set is absent.
std::vector<const XMLElement*> SetObjects(const XMLElement* model, const char* set) {
  const XMLElement* s = model->FirstChildElement(set);
  return Elements(s ? s->FirstChildElement("objects") : nullptr);
}

std::string LastPathElement(std::string_view path) {
  while (!path.empty() && path.back() == '/') path.remove_suffix(1);
  const std::size_t slash = path.rfind('/');
  return std::string(slash == std::string_view::npos ? path : path.substr(slash + 1));
}

// Body-fixed X-Y-Z Euler angles (OpenSim's orientation): Rx(a) Ry(b) Rz(c).
Eigen::Quaterniond BodyFixedXyz(const Eigen::Vector3d& angles_rad) {
  return Eigen::AngleAxisd(angles_rad.x(), Eigen::Vector3d::UnitX()) *
         Eigen::AngleAxisd(angles_rad.y(), Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(angles_rad.z(), Eigen::Vector3d::UnitZ());
}

// A frame fixed in a body (or Ground): body_from_frame.
struct FixedFrame {
  std::string body;
  Rigid3d body_from_frame;
};

struct OsimJoint {
  const XMLElement* element = nullptr;
  std::string name, kind;
  FixedFrame parent, child;
};

constexpr const char* kGround = "ground";

// Markers of a MarkerSet: on the body named by socket_parent_frame's last path element (OpenSim 4) or by
// <body> (OpenSim 3 marker-set files), at location.
std::vector<Marker> ReadMarkers(
    const OsimReader& r, const std::vector<const XMLElement*>& elements,
    const std::function<std::optional<int>(const std::string&)>& segment_of_body) {
  std::vector<Marker> markers;
  for (const XMLElement* m : elements) {
    const std::string name = m->Attribute("name") ? m->Attribute("name") : "";
    const std::string place = "MarkerSet/" + name;
    const XMLElement* frame = m->FirstChildElement("socket_parent_frame");
    if (!frame) frame = r.Child(m, "body", place);
    const std::string body = LastPathElement(r.Text(frame));
    const std::optional<int> segment = segment_of_body(body);
    if (!segment)
      r.Fail(m, place, "<" + std::string(frame->Name()) + "> names no body of the model: '" + body + "'");
    Marker marker;
    marker.name = name;
    marker.segment = *segment;
    marker.offset_in_segment = r.Vector3(r.Child(m, "location", place), place);
    markers.push_back(marker);
  }
  return markers;
}

class ModelImporter {
 public:
  ModelImporter(const OsimReader& reader, const XMLElement* model) : r_(reader), model_(model) {}

  KinematicModel Import() {
    const XMLElement* ground = model_->FirstChildElement("Ground");
    if (ground && ground->Attribute("name")) ground_ = ground->Attribute("name");
    for (const XMLElement* b : SetObjects(model_, "BodySet")) {
      if (std::string(b->Name()) != "Body")
        r_.Fail(b, "BodySet", std::string("a <") + b->Name() + "> is not a Body");
      const char* name = b->Attribute("name");
      if (!name || !bodies_.insert(name).second)
        r_.Fail(b, "BodySet", "a body without a name or with a name used twice");
    }
    std::vector<OsimJoint> joints;
    for (const XMLElement* e : SetObjects(model_, "JointSet")) joints.push_back(ReadJointFrames(e));
    // Parents first: the joint on Ground, then breadth-first by child body.
    std::map<std::string, int> joint_of_child;
    for (int i = 0; i < static_cast<int>(joints.size()); ++i) {
      const OsimJoint& j = joints[i];
      if (!bodies_.count(j.child.body)) r_.Fail(j.element, Place(j), "child frame is not on a body");
      if (!joint_of_child.emplace(j.child.body, i).second) {
        r_.Fail(j.element, Place(j), "body '" + j.child.body + "' is the child of two joints");
      }
    }
    std::vector<int> order;
    for (int i = 0; i < static_cast<int>(joints.size()); ++i) {
      if (joints[i].parent.body == ground_) order.push_back(i);
    }
    if (order.size() != 1) {
      throw Error(r_.source(), "JointSet",
                  "expected exactly one joint on Ground, found " + std::to_string(order.size()));
    }
    std::map<std::string, int> segment_of_body;
    std::vector<Joint> core_joints;
    for (std::size_t k = 0; k < order.size(); ++k) {
      const OsimJoint& j = joints[order[k]];
      Joint joint = ConvertJoint(j, k == 0 ? -1 : segment_of_body.at(j.parent.body));
      segment_of_body[j.child.body] = static_cast<int>(core_joints.size());
      core_joints.push_back(std::move(joint));
      for (int i = 0; i < static_cast<int>(joints.size()); ++i) {
        if (joints[i].parent.body == j.child.body) order.push_back(i);
      }
    }
    for (const std::string& body : bodies_) {
      if (!segment_of_body.count(body)) {
        throw Error(r_.source(), "BodySet/" + body, "the body is not connected to Ground by joints");
      }
    }
    std::vector<Marker> markers =
        ReadMarkers(r_, SetObjects(model_, "MarkerSet"), [&](const std::string& body) {
          const auto it = segment_of_body.find(body);
          return it == segment_of_body.end() ? std::optional<int>() : std::optional<int>(it->second);
        });
    const std::string name = model_->Attribute("name") ? model_->Attribute("name") : "";
    return WithInputContext(r_.source(), "Model",
                            [&] { return KinematicModel(name, std::move(core_joints), std::move(markers)); });
  }

 private:
  static std::string Place(const OsimJoint& j) { return "JointSet/" + j.name; }

  // A frame named by a socket of joint e: one of the joint's PhysicalOffsetFrames, or a body or Ground.
  FixedFrame ResolveFrame(const XMLElement* e, const std::string& place, const std::string& socket,
                          int depth = 0) const {
    const std::string name = LastPathElement(socket);
    if (name == ground_ || bodies_.count(name)) return {name, Rigid3d()};
    for (const XMLElement* f : Elements(e->FirstChildElement("frames"))) {
      if (!f->Attribute("name") || f->Attribute("name") != name) continue;
      if (std::string(f->Name()) != "PhysicalOffsetFrame") {
        r_.Fail(f, place, "frame '" + name + "' is a " + f->Name() + ", not a PhysicalOffsetFrame");
      }
      if (depth > 8) r_.Fail(f, place, "offset frames nest too deep (a cycle?)");
      const FixedFrame parent =
          ResolveFrame(e, place, r_.Text(r_.Child(f, "socket_parent", place)), depth + 1);
      const XMLElement* t = f->FirstChildElement("translation");
      const XMLElement* o = f->FirstChildElement("orientation");
      const Rigid3d parent_from_frame(o ? BodyFixedXyz(r_.Vector3(o, place)) : Eigen::Quaterniond::Identity(),
                                      t ? r_.Vector3(t, place) : Eigen::Vector3d::Zero());
      return {parent.body, parent.body_from_frame * parent_from_frame};
    }
    r_.Fail(e, place, "frame '" + socket + "' is neither a body nor one of the joint's frames");
  }

  OsimJoint ReadJointFrames(const XMLElement* e) const {
    OsimJoint j;
    j.element = e;
    j.kind = e->Name();
    j.name = e->Attribute("name") ? e->Attribute("name") : "";
    const std::string place = Place(j);
    j.parent = ResolveFrame(e, place, r_.Text(r_.Child(e, "socket_parent_frame", place)));
    j.child = ResolveFrame(e, place, r_.Text(r_.Child(e, "socket_child_frame", place)));
    return j;
  }

  std::vector<Coordinate> ReadCoordinates(const OsimJoint& j) const {
    std::vector<Coordinate> out;
    const std::string place = Place(j);
    for (const XMLElement* c : Elements(j.element->FirstChildElement("coordinates"))) {
      Coordinate coordinate;
      coordinate.name = c->Attribute("name") ? c->Attribute("name") : "";
      const std::string cplace = place + "/" + coordinate.name;
      if (const XMLElement* v = c->FirstChildElement("default_value"))
        coordinate.default_value = r_.Number(v, cplace);
      if (const XMLElement* v = c->FirstChildElement("range")) {
        const std::vector<double> range = r_.Numbers(v, cplace, 2);
        coordinate.range = {range[0], range[1]};
      }
      if (const XMLElement* v = c->FirstChildElement("clamped")) coordinate.clamped = r_.Bool(v, cplace);
      if (const XMLElement* v = c->FirstChildElement("locked")) coordinate.locked = r_.Bool(v, cplace);
      out.push_back(coordinate);
    }
    return out;
  }

  CoordinateFunction ReadFunction(const XMLElement* f, int coordinate, const std::string& place) const {
    const std::string kind = f->Name();
    const auto need_coordinate = [&] {
      if (coordinate < 0) r_.Fail(f, place, "a " + kind + " needs a coordinate");
    };
    try {
      if (kind == "Constant")
        return CoordinateFunction::Constant(r_.Number(r_.Child(f, "value", place), place));
      if (kind == "LinearFunction") {
        need_coordinate();
        const std::vector<double> c = r_.Numbers(r_.Child(f, "coefficients", place), place, 2);
        return CoordinateFunction::Linear(coordinate, c[0], c[1]);
      }
      if (kind == "SimmSpline" || kind == "NaturalCubicSpline") {
        need_coordinate();
        return CoordinateFunction::Spline(
            coordinate, r_.Numbers(r_.Child(f, "x", place), place),
            r_.Numbers(r_.Child(f, "y", place), place),
            kind == "SimmSpline" ? SplineEndCondition::kSimm : SplineEndCondition::kNatural);
      }
      if (kind == "MultiplierFunction") {
        const std::vector<const XMLElement*> inner = Elements(r_.Child(f, "function", place));
        if (inner.size() != 1) r_.Fail(f, place, "a MultiplierFunction needs one function");
        return ReadFunction(inner[0], coordinate, place)
            .Scaled(r_.Number(r_.Child(f, "scale", place), place));
      }
    } catch (const std::invalid_argument& e) {
      r_.Fail(f, place, kind + ": " + e.what());
    }
    r_.Fail(f, place,
            "function kind " + kind +
                " is not read (Constant, LinearFunction, SimmSpline, "
                "NaturalCubicSpline, MultiplierFunction)");
  }

  std::vector<TransformAxis> ReadSpatialTransform(const OsimJoint& j,
                                                  const std::vector<Coordinate>& coordinates,
                                                  std::vector<bool>* rotational) const {
    const std::string place = Place(j);
    const XMLElement* st = r_.Child(j.element, "SpatialTransform", place);
    static constexpr const char* kAxisNames[6] = {"rotation1",    "rotation2",    "rotation3",
                                                  "translation1", "translation2", "translation3"};
    std::vector<TransformAxis> out;
    for (int k = 0; k < 6; ++k) {
      const XMLElement* a = nullptr;
      for (const XMLElement* e : Elements(st)) {
        if (e->Attribute("name") && std::string(e->Attribute("name")) == kAxisNames[k]) a = e;
      }
      if (!a) r_.Fail(st, place, std::string("missing TransformAxis ") + kAxisNames[k]);
      const std::string aplace = place + "/" + kAxisNames[k];
      int coordinate = -1;
      const std::string names_text =
          a->FirstChildElement("coordinates") ? r_.Text(a->FirstChildElement("coordinates")) : std::string();
      const std::vector<std::string_view> names = SplitWhitespace(names_text);
      if (names.size() > 1) r_.Fail(a, aplace, "a function of several coordinates is not read");
      if (names.size() == 1) {
        for (std::size_t i = 0; i < coordinates.size(); ++i) {
          if (coordinates[i].name == names[0]) coordinate = static_cast<int>(i);
        }
        if (coordinate < 0)
          r_.Fail(a, aplace, "'" + std::string(names[0]) + "' is not a coordinate of the joint");
        if (k < 3) (*rotational)[coordinate] = true;
      }
      const XMLElement* function = nullptr;
      for (const XMLElement* e : Elements(a)) {
        const std::string n = e->Name();
        if (n != "coordinates" && n != "axis") function = e;
      }
      if (!function) r_.Fail(a, aplace, "missing function");
      const Eigen::Vector3d axis = r_.Vector3(r_.Child(a, "axis", aplace), aplace);
      if (!(axis.norm() > 1e-12)) r_.Fail(a, aplace, "axis is zero");
      CoordinateFunction f = ReadFunction(function, coordinate, aplace);
      // A constant along a coordinate's axis is still a constant (the coordinate drives nothing there).
      out.push_back({axis.normalized(), std::move(f)});
    }
    return out;
  }

  // A joint of another kind expressed as a spatial transform: rotations then translations about the frame
  // axes, each driven by the next coordinate.
  static std::vector<TransformAxis> StandardTransform(const std::vector<int>& rotation_axes,
                                                      const std::vector<int>& translation_axes) {
    std::vector<TransformAxis> out;
    int coordinate = 0;
    const auto add = [&](const std::vector<int>& axes) {
      for (int k = 0; k < 3; ++k) {
        TransformAxis t;
        t.axis = Eigen::Vector3d::Unit(k < static_cast<int>(axes.size()) ? axes[k] : k);
        if (k < static_cast<int>(axes.size())) t.function = CoordinateFunction::Linear(coordinate++, 1, 0);
        out.push_back(t);
      }
    };
    add(rotation_axes);
    add(translation_axes);
    return out;
  }

  Joint ConvertJoint(const OsimJoint& j, int parent) const {
    Joint joint;
    joint.name = j.child.body;
    joint.parent = parent;
    joint.offset_in_parent = j.parent.body_from_frame.translation;
    joint.rest_rotation = j.parent.body_from_frame.rotation.normalized();
    if (j.kind == "WeldJoint") {
      // parent_from_segment = P * C^-1, a fixed offset.
      const Rigid3d parent_from_segment = j.parent.body_from_frame * j.child.body_from_frame.Inverse();
      joint.type = JointType::kFixed;
      joint.offset_in_parent = parent_from_segment.translation;
      joint.rest_rotation = parent_from_segment.rotation.normalized();
      return joint;
    }
    joint.type = JointType::kCoordinate;
    joint.segment_from_child_frame = j.child.body_from_frame;
    joint.segment_from_child_frame.rotation.normalize();
    joint.coordinates = ReadCoordinates(j);
    std::vector<bool> rotational(joint.coordinates.size(), false);
    std::size_t expected = 0;
    if (j.kind == "CustomJoint") {
      joint.transform = ReadSpatialTransform(j, joint.coordinates, &rotational);
      expected = joint.coordinates.size();
    } else if (j.kind == "PinJoint") {
      joint.transform = StandardTransform({2}, {}), rotational = {true}, expected = 1;
    } else if (j.kind == "SliderJoint") {
      joint.transform = StandardTransform({}, {0}), rotational = {false}, expected = 1;
    } else if (j.kind == "UniversalJoint") {
      joint.transform = StandardTransform({0, 1}, {}), rotational = {true, true}, expected = 2;
    } else if (j.kind == "GimbalJoint") {
      joint.transform = StandardTransform({0, 1, 2}, {}), rotational = {true, true, true}, expected = 3;
    } else {
      r_.Fail(
          j.element, Place(j),
          "joint kind " + j.kind +
              " is not read (CustomJoint, WeldJoint, PinJoint, SliderJoint, UniversalJoint, GimbalJoint)");
    }
    if (joint.coordinates.size() != expected) {
      r_.Fail(j.element, Place(j),
              "a " + j.kind + " needs " + std::to_string(expected) + " coordinates, has " +
                  std::to_string(joint.coordinates.size()));
    }
    for (std::size_t i = 0; i < joint.coordinates.size(); ++i) {
      joint.coordinates[i].kind =
          rotational[i] ? CoordinateKind::kRotational : CoordinateKind::kTranslational;
    }
    return joint;
  }

  const OsimReader& r_;
  const XMLElement* model_;
  std::string ground_ = kGround;
  std::set<std::string> bodies_;
};

}  // namespace

KinematicModel OsimModelFromString(const std::string& xml, const std::string& source_name) {
  const OsimReader reader(source_name);
  tinyxml2::XMLDocument doc;
  Parse(xml, source_name, &doc);
  const XMLElement* root = doc.RootElement();
  if (!root || std::string(root->Name()) != "OpenSimDocument") {
    throw Error(source_name, "", "expected an <OpenSimDocument>");
  }
  const int version = root->IntAttribute("Version", 0);
  if (version < 40000) {
    reader.Fail(root, "OpenSimDocument",
                "Version " + std::to_string(version) + " is not read: expected OpenSim 4 (Version >= 40000)");
  }
  return ModelImporter(reader, reader.Child(root, "Model", "OpenSimDocument")).Import();
}

KinematicModel ReadOsimModel(const std::string& path) {
  return OsimModelFromString(ReadFileToString(path), path);
}

KinematicModel ApplyOsimIkSetupFromString(const KinematicModel& model, const std::string& xml,
                                          const std::string& source_name) {
  const OsimReader reader(source_name);
  tinyxml2::XMLDocument doc;
  const XMLElement* tool =
      TopElement(xml, source_name, &doc, "InverseKinematicsTool", "an <InverseKinematicsTool>");
  const XMLElement* set = reader.Child(tool, "IKTaskSet", "InverseKinematicsTool");
  std::vector<Marker> markers = model.markers();
  for (Marker& m : markers) m.weight = 0;
  std::vector<CoordinateTask> tasks;
  for (const XMLElement* t : Elements(set->FirstChildElement("objects"))) {
    const std::string kind = t->Name();
    const std::string name = t->Attribute("name") ? t->Attribute("name") : "";
    const std::string place = "IKTaskSet/" + name;
    const bool apply = reader.Applied(t, place);
    const double weight =
        t->FirstChildElement("weight") ? reader.Number(t->FirstChildElement("weight"), place) : 1;
    if (!(weight >= 0)) reader.Fail(t, place, "weight must not be negative");
    if (kind == "IKMarkerTask") {
      const auto index = model.MarkerIndex(name);
      if (!index) reader.Fail(t, place, "the model has no marker '" + name + "'");
      markers[*index].weight = apply ? weight : 0;
    } else if (kind == "IKCoordinateTask") {
      if (!model.FindCoordinate(name)) reader.Fail(t, place, "the model has no coordinate '" + name + "'");
      if (!apply) continue;
      CoordinateTask task;
      task.coordinate = name;
      task.weight = weight;
      const std::string type = t->FirstChildElement("value_type")
                                   ? reader.Text(t->FirstChildElement("value_type"))
                                   : "default_value";
      if (type == "default_value") {
        task.target = CoordinateTask::Target::kDefaultValue;
      } else if (type == "manual_value") {
        task.target = CoordinateTask::Target::kManualValue;
      } else if (type == "from_file") {
        task.target = CoordinateTask::Target::kFromFile;
      } else {
        reader.Fail(t, place, "value_type '" + type + "': expected default_value, manual_value or from_file");
      }
      if (const XMLElement* v = t->FirstChildElement("value")) task.value = reader.Number(v, place);
      tasks.push_back(task);
    } else {
      reader.Fail(t, place, "task kind " + kind + " is not read (IKMarkerTask, IKCoordinateTask)");
    }
  }
  return WithInputContext(source_name, "IKTaskSet", [&] {
    return model.WithMarkers(std::move(markers)).WithCoordinateTasks(std::move(tasks));
  });
}

KinematicModel ApplyOsimMarkerSetFromString(const KinematicModel& model, const std::string& xml,
                                            const std::string& source_name) {
  const OsimReader reader(source_name);
  tinyxml2::XMLDocument doc;
  const XMLElement* set = TopElement(xml, source_name, &doc, "MarkerSet", "a <MarkerSet>");
  std::vector<Marker> markers = ReadMarkers(reader, Elements(set->FirstChildElement("objects")),
                                            [&](const std::string& body) { return model.JointIndex(body); });
  return WithInputContext(source_name, "MarkerSet", [&] { return model.WithMarkers(std::move(markers)); });
}

KinematicModel ApplyOsimMarkerSet(const KinematicModel& model, const std::string& marker_set_path) {
  return ApplyOsimMarkerSetFromString(model, ReadFileToString(marker_set_path), marker_set_path);
}

KinematicModel ApplyOsimIkSetup(const KinematicModel& model, const std::string& setup_path) {
  return ApplyOsimIkSetupFromString(model, ReadFileToString(setup_path), setup_path);
}

OsimScaleSetup OsimScaleSetupFromString(const std::string& xml, const std::string& source_name) {
  const OsimReader reader(source_name);
  tinyxml2::XMLDocument doc;
  const XMLElement* tool = TopElement(xml, source_name, &doc, "ScaleTool", "a <ScaleTool>");
  const XMLElement* scaler = reader.Child(tool, "ModelScaler", "ScaleTool");
  const std::string place = "ScaleTool/ModelScaler";
  OsimScaleSetup setup;
  if (!reader.Applied(scaler, place)) return setup;
  const std::string order = reader.Text(reader.Child(scaler, "scaling_order", place));
  for (std::string_view step : SplitWhitespace(order)) {
    if (step != "measurements" && step != "manualScale")
      reader.Fail(scaler, place,
                  "<scaling_order>: '" + std::string(step) + "' (expected measurements or manualScale)");
    setup.scaling_order.emplace_back(step);
  }
  if (const XMLElement* set = scaler->FirstChildElement("MeasurementSet")) {
    for (const XMLElement* m : Elements(set->FirstChildElement("objects"))) {
      OsimScaleMeasurement measurement;
      measurement.name = m->Attribute("name") ? m->Attribute("name") : "";
      const std::string where = place + "/MeasurementSet/" + measurement.name;
      if (!reader.Applied(m, where)) continue;
      const XMLElement* pairs = reader.Child(m, "MarkerPairSet", where);
      for (const XMLElement* pair : Elements(pairs->FirstChildElement("objects"))) {
        const XMLElement* markers = reader.Child(pair, "markers", where);
        const std::string text = reader.Text(markers);
        const std::vector<std::string_view> names = SplitWhitespace(text);
        if (names.size() != 2) reader.Fail(markers, where, "<markers>: expected two marker names");
        measurement.marker_pairs.push_back({std::string(names[0]), std::string(names[1])});
      }
      const XMLElement* bodies = reader.Child(m, "BodyScaleSet", where);
      for (const XMLElement* body : Elements(bodies->FirstChildElement("objects"))) {
        const std::string name = body->Attribute("name") ? body->Attribute("name") : "";
        const XMLElement* axes = body->FirstChildElement("axes");
        const std::string text = axes ? reader.Text(axes) : "X Y Z";
        if (SplitWhitespace(text) != std::vector<std::string_view>{"X", "Y", "Z"})
          reader.Fail(body, where + "/" + name,
                      "<axes> '" + text + "': only uniform scaling (X Y Z) is read");
        measurement.bodies.push_back(name);
      }
      if (measurement.marker_pairs.empty())
        reader.Fail(m, where, "a measurement needs at least one marker pair");
      setup.measurements.push_back(std::move(measurement));
    }
  }
  if (const XMLElement* set = scaler->FirstChildElement("ScaleSet")) {
    for (const XMLElement* scale : Elements(set->FirstChildElement("objects"))) {
      const std::string where = place + "/ScaleSet";
      const std::string body = reader.Text(reader.Child(scale, "segment", where));
      if (!reader.Applied(scale, where + "/" + body)) continue;
      const std::vector<double> f =
          reader.Numbers(reader.Child(scale, "scales", where), where + "/" + body, 3);
      if (f[0] != f[1] || f[1] != f[2])
        reader.Fail(scale, where + "/" + body,
                    "<scales>: only uniform scaling (three equal factors) is read");
      if (!(f[0] > 0)) reader.Fail(scale, where + "/" + body, "<scales>: factors must be positive");
      setup.manual_scales.push_back({body, f[0]});
    }
  }
  if (const XMLElement* range = scaler->FirstChildElement("time_range")) {
    const std::vector<double> t = reader.Numbers(range, place, 2);
    if (!(t[0] <= t[1])) reader.Fail(range, place, "<time_range>: the start is after the end");
    setup.start_time_s = t[0];
    setup.end_time_s = t[1];
  }
  if (const XMLElement* file = scaler->FirstChildElement("marker_file"))
    setup.marker_file = reader.Text(file);
  return setup;
}

OsimScaleSetup ReadOsimScaleSetup(const std::string& setup_path) {
  return OsimScaleSetupFromString(ReadFileToString(setup_path), setup_path);
}

}  // namespace mocap
