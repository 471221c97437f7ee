#pragma once
// STEP and IGES files written on the fly with OpenCASCADE for the import tests (FACETRAY_TEST_OCCT builds only):
// named, coloured primitives placed as components of one assembly, in millimetres or metres.
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <IGESCAFControl_Writer.hxx>
#include <IGESControl_Controller.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Quantity_Color.hxx>
#include <STEPCAFControl_Writer.hxx>
#include <STEPControl_Controller.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp_Explorer.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_ColorTool.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>
#include <gp_Ax2.hxx>
#include <gp_Trsf.hxx>

#include <array>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace facetray::test::cad {

using Rgb = std::array<double, 3>;

struct Part {
  std::string name;
  TopoDS_Shape shape;               // in the file's unit
  std::optional<Rgb> colour;        // on the part (prototype)
  gp_Trsf placement;                // of its one instance in the assembly
  std::optional<Rgb> first_face_colour;  // a colour of its own on the shape's first face
};

inline TopoDS_Shape box(double a, double b, double c) { return BRepPrimAPI_MakeBox(a, b, c).Shape(); }
inline TopoDS_Shape cylinder(double r, double h) { return BRepPrimAPI_MakeCylinder(r, h).Shape(); }
inline TopoDS_Shape sphere(double r) { return BRepPrimAPI_MakeSphere(r).Shape(); }

inline gp_Trsf translation(double x, double y, double z) {
  gp_Trsf t;
  t.SetTranslation(gp_Vec(x, y, z));
  return t;
}

// The parts as components of an assembly named `assembly`, written as STEP (.step/.stp) or IGES (.iges/.igs)
// with `unit` ("MM" or "M") as the file's length unit; the parts' shapes are in that unit.
inline void write(const std::filesystem::path& path, const std::vector<Part>& parts, const std::string& unit = "MM",
                  const std::string& assembly = "Spacecraft") {
  Message::DefaultMessenger()->ChangePrinters().Clear();  // the writers' statistics would fill the test log
  const Handle(XCAFApp_Application) app = XCAFApp_Application::GetApplication();
  Handle(TDocStd_Document) doc;
  app->NewDocument("MDTV-XCAF", doc);
  XCAFDoc_DocumentTool::SetLengthUnit(doc, unit == "M" ? 1.0 : 0.001);
  const Handle(XCAFDoc_ShapeTool) shapes = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
  const Handle(XCAFDoc_ColorTool) colours = XCAFDoc_DocumentTool::ColorTool(doc->Main());
  const TDF_Label root = shapes->NewShape();
  TDataStd_Name::Set(root, assembly.c_str());
  for (const Part& p : parts) {
    const TDF_Label label = shapes->AddShape(p.shape, false);
    TDataStd_Name::Set(label, p.name.c_str());
    if (p.colour)
      colours->SetColor(label, Quantity_Color((*p.colour)[0], (*p.colour)[1], (*p.colour)[2], Quantity_TOC_RGB),
                        XCAFDoc_ColorGen);
    if (p.first_face_colour) {
      const TDF_Label face = shapes->AddSubShape(label, TopExp_Explorer(p.shape, TopAbs_FACE).Current());
      const Rgb& c = *p.first_face_colour;
      colours->SetColor(face, Quantity_Color(c[0], c[1], c[2], Quantity_TOC_RGB), XCAFDoc_ColorSurf);
    }
    shapes->AddComponent(root, label, TopLoc_Location(p.placement));
  }
  shapes->UpdateAssemblies();
  std::string ext = path.extension().string();
  bool ok = false;
  if (ext == ".step" || ext == ".stp") {
    STEPControl_Controller::Init();
    Interface_Static::SetCVal("write.step.unit", unit.c_str());
    STEPCAFControl_Writer writer;
    ok = writer.Transfer(doc, STEPControl_AsIs) && writer.Write(path.c_str()) == IFSelect_RetDone;
  } else {
    IGESControl_Controller::Init();
    Interface_Static::SetCVal("write.iges.unit", unit.c_str());
    IGESCAFControl_Writer writer;
    ok = writer.Transfer(doc) && writer.Write(path.c_str());
  }
  app->Close(doc);
  if (!ok) throw std::runtime_error("test fixture: OpenCASCADE could not write " + path.string());
}

}  // namespace facetray::test::cad
