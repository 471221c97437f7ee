// STEP and IGES through OpenCASCADE 7.6 (docs/step-iges.md): the file is read into an XCAF document (names,
// colours, assembly placements), every placed part is tessellated with BRepMesh, and each face's exact B-rep area
// is compared with its triangles' area for the solver's error estimate.
#include <BRepBndLib.hxx>
#include <BRepGProp.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <GProp_GProps.hxx>
#include <IGESCAFControl_Reader.hxx>
#include <IGESData_GlobalSection.hxx>
#include <IGESData_IGESModel.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Poly_Triangulation.hxx>
#include <Quantity_Color.hxx>
#include <STEPCAFControl_Reader.hxx>
#include <STEPControl_Reader.hxx>
#include <Standard_Failure.hxx>
#include <TColStd_SequenceOfAsciiString.hxx>
#include <TDF_Label.hxx>
#include <TDF_LabelSequence.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_ColorTool.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "geometry/cad_import.hpp"
#include "tables/input_error.hpp"

namespace facetray {

bool cad_import_available() { return true; }

namespace {

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& message) {
  throw InputError(located(path.string(), 0, message));
}

// OpenCASCADE's readers, its session statics and the XCAF application are process-wide: one read at a time.
std::mutex& occt_mutex() {
  static std::mutex m;
  return m;
}

// OpenCASCADE reports on its default messenger, which prints to stdout; `inspect --json` must stay clean.
class QuietMessenger {
 public:
  QuietMessenger() : messenger_(Message::DefaultMessenger()), saved_(messenger_->Printers()) {
    messenger_->ChangePrinters().Clear();
  }
  ~QuietMessenger() { messenger_->ChangePrinters() = saved_; }
  QuietMessenger(const QuietMessenger&) = delete;
  QuietMessenger& operator=(const QuietMessenger&) = delete;

 private:
  Handle(Message_Messenger) messenger_;
  Message_SequenceOfPrinters saved_;
};

// An XCAF document, closed (and freed) when it goes out of scope.
class XcafDocument {
 public:
  XcafDocument() : app_(XCAFApp_Application::GetApplication()) {
    app_->NewDocument("MDTV-XCAF", doc_);
    // Metres: the readers scale every representation's own length unit to the document's (OCCT 7.6).
    XCAFDoc_DocumentTool::SetLengthUnit(doc_, 1.0);
  }
  ~XcafDocument() {
    if (!doc_.IsNull() && doc_->IsOpened()) app_->Close(doc_);
  }
  XcafDocument(const XcafDocument&) = delete;
  XcafDocument& operator=(const XcafDocument&) = delete;
  Handle(TDocStd_Document)& doc() { return doc_; }

 private:
  Handle(XCAFApp_Application) app_;
  Handle(TDocStd_Document) doc_;
};

struct LengthUnit {
  std::string name;  // facetray's short name where it has one ("mm"), else the file's
  double scale = 0;  // metres per unit; 0 when unknown
};

// STEP unit names as OpenCASCADE reports them (STEPControl_Reader::FileUnits), in lower case.
LengthUnit step_unit(std::string name) {
  for (auto& ch : name) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  static const std::map<std::string, LengthUnit> known = {
      {"millimetre", {"mm", 1e-3}}, {"millimeter", {"mm", 1e-3}}, {"metre", {"m", 1.0}},
      {"meter", {"m", 1.0}},        {"centimetre", {"cm", 1e-2}}, {"centimeter", {"cm", 1e-2}},
      {"kilometre", {"km", 1e3}},   {"kilometer", {"km", 1e3}},   {"micrometre", {"um", 1e-6}},
      {"micrometer", {"um", 1e-6}}, {"inch", {"in", 0.0254}},     {"foot", {"ft", 0.3048}},
      {"mile", {"mi", 1609.344}},   {"mil", {"mil", 2.54e-5}}};
  auto it = known.find(name);
  return it != known.end() ? it->second : LengthUnit{name, 0.0};
}

// IGES global-section unit flag (IGES 5.3, section 2.2.4.3, parameter 14).
LengthUnit iges_unit(int flag, const std::string& name) {
  switch (flag) {
    case 1: return {"in", 0.0254};
    case 2: return {"mm", 1e-3};
    case 4: return {"ft", 0.3048};
    case 5: return {"mi", 1609.344};
    case 6: return {"m", 1.0};
    case 7: return {"km", 1e3};
    case 8: return {"mil", 2.54e-5};
    case 9: return {"um", 1e-6};
    case 10: return {"cm", 1e-2};
    case 11: return {"uin", 2.54e-8};
    default: return {name, 0.0};
  }
}

std::string label_name(const TDF_Label& label) {
  Handle(TDataStd_Name) name;
  if (label.IsNull() || !label.FindAttribute(TDataStd_Name::GetID(), name)) return "";
  return TCollection_AsciiString(name->Get()).ToCString();  // non-ASCII names become UTF-8
}

std::optional<Quantity_Color> label_colour(const Handle(XCAFDoc_ColorTool)& colours, const TDF_Label& label) {
  Quantity_Color c;
  if (colours->GetColor(label, XCAFDoc_ColorSurf, c) || colours->GetColor(label, XCAFDoc_ColorGen, c)) return c;
  return std::nullopt;
}

// "#RRGGBB" from the file's RGB components in [0, 1] (Quantity_TOC_RGB holds them as read), x 255 rounded.
std::string hex_colour(const std::optional<Quantity_Color>& c) {
  if (!c) return "";
  double rgb[3];
  c->Values(rgb[0], rgb[1], rgb[2], Quantity_TOC_RGB);
  int v[3];
  for (int k = 0; k < 3; ++k) v[k] = static_cast<int>(std::lround(std::clamp(rgb[k], 0.0, 1.0) * 255.0));
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02X%02X%02X", v[0], v[1], v[2]);
  return buf;
}

// One placed simple shape: the prototype's label, its placement and the colour it inherits.
struct Leaf {
  TDF_Label proto;
  TopLoc_Location location;
  std::string name;
  std::optional<Quantity_Color> colour;
};

// Walks the assembly tree: an instance's placement composes with its parents'; its colour is its own, else its
// prototype's, else its parent's.
void collect(const Handle(XCAFDoc_ColorTool)& colours, const TDF_Label& label, const TopLoc_Location& location,
             std::optional<Quantity_Color> inherited, const std::optional<Quantity_Color>& instance_colour,
             const std::string& instance_name, int depth, const std::filesystem::path& path, std::vector<Leaf>& out) {
  if (depth > 64) fail(path, "assembly nested more than 64 levels deep (a cycle?)");
  const std::optional<Quantity_Color> own = label_colour(colours, label);
  const std::optional<Quantity_Color> colour = instance_colour ? instance_colour : own ? own : inherited;
  if (XCAFDoc_ShapeTool::IsAssembly(label)) {
    TDF_LabelSequence components;
    XCAFDoc_ShapeTool::GetComponents(label, components, false);
    for (int i = 1; i <= components.Length(); ++i) {
      TDF_Label ref;
      if (!XCAFDoc_ShapeTool::GetReferredShape(components(i), ref)) continue;
      collect(colours, ref, location * XCAFDoc_ShapeTool::GetLocation(components(i)), colour,
              label_colour(colours, components(i)), label_name(components(i)), depth + 1, path, out);
    }
    return;
  }
  std::string name = label_name(label);
  if (name.empty()) name = instance_name;
  out.push_back({label, location, name, colour});
}

double triangle_area(const gp_Pnt& a, const gp_Pnt& b, const gp_Pnt& c) {
  return 0.5 * gp_Vec(a, b).Crossed(gp_Vec(a, c)).Magnitude();
}

// Reads the file into `doc` (metres); returns the file's declared length unit.
LengthUnit read_into(const std::filesystem::path& path, bool step, Handle(TDocStd_Document)& doc) {
  const std::string file = path.string();
  if (step) {
    STEPCAFControl_Reader reader;
    reader.SetColorMode(true);
    reader.SetNameMode(true);
    reader.SetLayerMode(false);
    reader.SetPropsMode(false);
    reader.SetGDTMode(false);
    reader.SetMatMode(false);
    reader.SetViewMode(false);
    if (reader.ReadFile(file.c_str()) != IFSelect_RetDone)
      fail(path, "cannot read STEP file (OpenCASCADE): not a valid ISO 10303-21 file");
    if (reader.NbRootsForTransfer() == 0) fail(path, "STEP file has no shapes (no product with geometry)");
    TColStd_SequenceOfAsciiString lengths, angles, solid_angles;
    reader.ChangeReader().FileUnits(lengths, angles, solid_angles);
    LengthUnit unit;
    std::set<std::string> seen;
    for (int i = 1; i <= lengths.Length(); ++i) {
      const LengthUnit u = step_unit(lengths(i).ToCString());
      if (!seen.insert(u.name).second) continue;
      // Several contexts with different units: each is converted; the report says "mixed".
      unit = seen.size() == 1 ? u : LengthUnit{unit.name + ", " + u.name, 0.0};
    }
    if (!reader.Transfer(doc)) fail(path, "cannot transfer the STEP file's shapes (OpenCASCADE)");
    return unit;
  }
  IGESCAFControl_Reader reader;
  reader.SetColorMode(true);
  reader.SetNameMode(true);
  reader.SetLayerMode(false);
  if (reader.ReadFile(file.c_str()) != IFSelect_RetDone)
    fail(path, "cannot read IGES file (OpenCASCADE): not a valid IGES file");
  LengthUnit unit;
  if (Handle(IGESData_IGESModel) model = Handle(IGESData_IGESModel)::DownCast(reader.Model()); !model.IsNull()) {
    const IGESData_GlobalSection& g = model->GlobalSection();
    const Handle(TCollection_HAsciiString) name = g.UnitName();
    unit = iges_unit(g.UnitFlag(), name.IsNull() ? "" : name->ToCString());
  }
  if (reader.NbRootsForTransfer() == 0) fail(path, "IGES file has no shapes (no surface or solid entity)");
  if (!reader.Transfer(doc)) fail(path, "cannot transfer the IGES file's shapes (OpenCASCADE)");
  return unit;
}

struct Slot {
  size_t leaf;
  std::string colour;
  bool operator<(const Slot& o) const { return leaf != o.leaf ? leaf < o.leaf : colour < o.colour; }
};

RawMesh import(const std::filesystem::path& path, const CadTessellation& tess, double model_unit_scale,
               const std::string& model_units, CadReport& report) {
  const bool step = [&] {
    std::string ext = path.extension().string();
    for (auto& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    return ext == ".step" || ext == ".stp";
  }();
  XcafDocument document;
  const LengthUnit unit = read_into(path, step, document.doc());
  report.format = step ? "STEP" : "IGES";
  report.file_unit = unit.name;
  report.file_unit_scale = unit.scale;
  report.model_units = model_units;

  const Handle(XCAFDoc_ShapeTool) shapes = XCAFDoc_DocumentTool::ShapeTool(document.doc()->Main());
  const Handle(XCAFDoc_ColorTool) colours = XCAFDoc_DocumentTool::ColorTool(document.doc()->Main());
  TDF_LabelSequence roots;
  shapes->GetFreeShapes(roots);
  std::vector<Leaf> leaves;
  for (int i = 1; i <= roots.Length(); ++i)
    collect(colours, roots(i), TopLoc_Location(), std::nullopt, std::nullopt, "", 0, path, leaves);

  Bnd_Box box;
  size_t faces = 0;
  for (const Leaf& leaf : leaves) {
    const TopoDS_Shape shape = XCAFDoc_ShapeTool::GetShape(leaf.proto);
    for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next()) ++faces;
    if (!shape.IsNull()) BRepBndLib::Add(shape.Moved(leaf.location), box);
  }
  const std::string kind = step ? "STEP" : "IGES";
  if (faces == 0 || box.IsVoid()) fail(path, kind + " file has no shapes with surfaces (no solid, shell or face)");
  const double diagonal = std::sqrt(box.SquareExtent());
  report.linear = tess.linear > 0.0 ? tess.linear : kCadDefaultLinearRelative * diagonal;
  report.angular = tess.angular > 0.0 ? tess.angular : kCadDefaultAngular;
  if (!(report.linear > 0.0) || !std::isfinite(report.linear))
    fail(path, kind + " file: its shapes have no extent to tessellate");

  const double collapsed = 1e-9 * diagonal;  // metres: corners closer than this are one point
  RawMesh mesh;
  std::map<Slot, int> slots;
  std::set<int> meshed;  // prototypes already tessellated (instances share their faces' triangulations)
  uint64_t untessellated = 0;
  for (size_t li = 0; li < leaves.size(); ++li) {
    const Leaf& leaf = leaves[li];
    const TopoDS_Shape shape = XCAFDoc_ShapeTool::GetShape(leaf.proto);
    if (shape.IsNull()) continue;
    // Serial meshing: the same triangles on every run and no thread pool beside facetray's own.
    if (meshed.insert(leaf.proto.Tag()).second)
      BRepMesh_IncrementalMesh(shape, report.linear, false, report.angular, false);
    const double scale = leaf.location.Transformation().ScaleFactor();
    for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next()) {
      const TopoDS_Face& face = TopoDS::Face(ex.Current());
      TDF_Label sub;
      std::optional<Quantity_Color> colour = leaf.colour;
      if (shapes->FindSubShape(leaf.proto, face, sub))
        if (auto own = label_colour(colours, sub)) colour = own;  // a face's own colour is the most specific
      const Slot key{li, hex_colour(colour)};
      auto [it, inserted] = slots.try_emplace(key, static_cast<int>(mesh.material_names.size()));
      if (inserted) {
        const std::string name = leaf.name.empty() ? "part " + std::to_string(li + 1) : leaf.name;
        mesh.material_names.push_back(name);
        mesh.material_colours.push_back(key.colour);
        CadPart part;
        part.name = name;
        part.colour = key.colour;
        report.parts.push_back(std::move(part));
      }
      CadPart& part = report.parts[static_cast<size_t>(it->second)];
      GProp_GProps props;
      BRepGProp::SurfaceProperties(face, props);
      const double brep_area = std::abs(props.Mass()) * scale * scale;
      part.brep_area += brep_area;

      TopLoc_Location face_location;
      const Handle(Poly_Triangulation) tri = BRep_Tool::Triangulation(face, face_location);
      if (tri.IsNull() || tri->NbTriangles() == 0) {  // its whole area is missing from the triangles
        ++untessellated;
        report.tessellation_area += brep_area;
        continue;
      }
      const gp_Trsf trsf = (leaf.location * face_location).Transformation();
      // Reversed faces and mirroring placements flip the winding; two of them cancel.
      const bool flip = (face.Orientation() == TopAbs_REVERSED) != trsf.IsNegative();
      const uint32_t base = static_cast<uint32_t>(mesh.vertices.size());
      std::vector<gp_Pnt> nodes(static_cast<size_t>(tri->NbNodes()));
      for (int n = 1; n <= tri->NbNodes(); ++n) {
        nodes[size_t(n - 1)] = tri->Node(n).Transformed(trsf);
        const gp_Pnt& p = nodes[size_t(n - 1)];
        mesh.vertices.emplace_back(p.X() / model_unit_scale, p.Y() / model_unit_scale, p.Z() / model_unit_scale);
      }
      double face_area = 0.0;
      for (int t = 1; t <= tri->NbTriangles(); ++t) {
        int a = 0, b = 0, c = 0;
        tri->Triangle(t).Get(a, b, c);
        if (a < 1 || b < 1 || c < 1 || a > tri->NbNodes() || b > tri->NbNodes() || c > tri->NbNodes())
          fail(path, "OpenCASCADE returned a triangle with a node index out of range");
        if (flip) std::swap(b, c);
        const gp_Pnt &pa = nodes[size_t(a - 1)], &pb = nodes[size_t(b - 1)], &pc = nodes[size_t(c - 1)];
        // A degenerate edge (a sphere's pole, a cone's apex) gives triangles with two corners on one point: no
        // area, no surface; leave them out rather than have build_geometry warn about every sphere.
        if (pa.Distance(pb) <= collapsed || pb.Distance(pc) <= collapsed || pc.Distance(pa) <= collapsed) continue;
        mesh.triangles.push_back({base + uint32_t(a - 1), base + uint32_t(b - 1), base + uint32_t(c - 1)});
        mesh.triangle_material.push_back(it->second);
        face_area += triangle_area(pa, pb, pc);
        ++part.triangles;
      }
      part.mesh_area += face_area;
      report.tessellation_area += std::abs(brep_area - face_area);
    }
  }
  if (untessellated > 0)
    mesh.warnings.push_back(located(path.string(), 0,
                                    std::to_string(untessellated) +
                                        " face(s) could not be tessellated and are left out; their area counts "
                                        "in the tessellation error"));
  if (mesh.triangles.empty()) fail(path, "OpenCASCADE could not tessellate any face of the " + kind + " file");
  return mesh;
}

}  // namespace

RawMesh read_cad(const std::filesystem::path& path, const CadTessellation& tessellation, double model_unit_scale,
                 const std::string& model_units, CadReport* report) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) fail(path, "mesh file not found");
  if (std::filesystem::is_directory(path, ec)) fail(path, "is a folder, not a mesh file");
  if (std::filesystem::file_size(path, ec) == 0 && !ec) fail(path, "empty mesh: the file is empty");
  if (!std::ifstream(path, std::ios::binary)) fail(path, "mesh file cannot be opened (permissions?)");
  if (!(model_unit_scale > 0.0) || !std::isfinite(model_unit_scale))
    fail(path, "internal: the model's unit scale must be a positive number of metres");
  CadReport local;
  CadReport& out = report ? *report : local;
  out = CadReport{};
  const std::lock_guard<std::mutex> lock(occt_mutex());
  const QuietMessenger quiet;
  try {
    return import(path, tessellation, model_unit_scale, model_units, out);
  } catch (const Standard_Failure& e) {
    fail(path, std::string("cannot read the file (OpenCASCADE): ") + e.GetMessageString());
  }
}

}  // namespace facetray
