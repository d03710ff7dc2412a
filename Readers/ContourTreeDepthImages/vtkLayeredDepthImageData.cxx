// SPDX-License-Identifier: BSD-3-Clause
#include "vtkLayeredDepthImageData.h"

#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkIdTypeArray.h"
#include "vtkImageData.h"
#include "vtkIntArray.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkTypeUInt32Array.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnsignedShortArray.h"

#include <cmath>
#include <limits>

vtkStandardNewMacro(vtkLayeredDepthImageData);

namespace ldi = raysuite::ldi;

namespace
{
template <typename Array, typename T>
vtkSmartPointer<Array> Wrap(const char* name, const std::vector<T>& values, int components = 1)
{
  auto a = vtkSmartPointer<Array>::New();
  a->SetName(name);
  a->SetNumberOfComponents(components);
  a->SetNumberOfTuples(vtkIdType(values.size() / std::size_t(components)));
  std::copy(values.begin(), values.end(), a->GetPointer(0));
  return a;
}

template <typename Array, typename T>
bool Unwrap(vtkFieldData* fd, const char* name, std::vector<T>& out, std::string& error,
  bool optional = false)
{
  auto* a = Array::SafeDownCast(fd->GetAbstractArray(name));
  if (!a)
  {
    if (!optional && error.empty())
      error = std::string("field array ") + name + " is missing or has the wrong type";
    out.clear();
    return false;
  }
  const auto* p = a->GetPointer(0);
  out.assign(p, p + a->GetNumberOfValues());
  return true;
}
} // namespace

void vtkLayeredDepthImageData::Store(const ldi::View& view,
  const std::vector<ldi::Branch>& branches, const std::vector<std::uint8_t>& rgba,
  vtkImageData* image)
{
  const auto& cam = view.Cam;
  image->Initialize();
  image->SetDimensions(cam.Width, cam.Height, 1);
  image->SetSpacing(1, 1, 1);
  image->SetOrigin(0, 0, 0);
  auto* pd = image->GetPointData();
  auto color = Wrap<vtkUnsignedCharArray>("RGBA", rgba, 4);
  pd->AddArray(color);
  pd->SetActiveScalars("RGBA");
  pd->AddArray(Wrap<vtkTypeUInt32Array>("FragmentCount", view.Counts));
  std::vector<float> front(view.Counts.size(), std::numeric_limits<float>::quiet_NaN());
  std::size_t f = 0;
  for (std::size_t p = 0; p < view.Counts.size(); f += view.Counts[p++])
    if (view.Counts[p])
      front[p] = view.Depth[f];
  pd->AddArray(Wrap<vtkFloatArray>("Depth", front));

  auto* fd = image->GetFieldData();
  fd->AddArray(Wrap<vtkFloatArray>("FragmentDepth", view.Depth));
  fd->AddArray(Wrap<vtkTypeUInt32Array>("FragmentBranch", view.BranchIds));
  fd->AddArray(Wrap<vtkUnsignedShortArray>("FragmentNormal", view.Normals));
  if (!view.Scalars.empty())
    fd->AddArray(Wrap<vtkFloatArray>("FragmentScalar", view.Scalars));
  auto column = [&](const char* name, auto get)
  {
    std::vector<double> v(branches.size());
    for (std::size_t b = 0; b < branches.size(); ++b)
      v[b] = double(get(branches[b]));
    fd->AddArray(Wrap<vtkDoubleArray>(name, v));
  };
  column("LdiBranchId", [](const ldi::Branch& b) { return b.Id; });
  column("LdiBranchParent", [](const ldi::Branch& b) { return b.Parent; });
  column("LdiBranchSaddleVertex", [](const ldi::Branch& b) { return b.SaddleVertex; });
  column("LdiBranchExtremumVertex", [](const ldi::Branch& b) { return b.ExtremumVertex; });
  column("LdiBranchSaddleValue", [](const ldi::Branch& b) { return b.SaddleValue; });
  column("LdiBranchExtremumValue", [](const ldi::Branch& b) { return b.ExtremumValue; });
  column("LdiBranchPersistence", [](const ldi::Branch& b) { return b.Persistence; });
  column("LdiBranchVolume", [](const ldi::Branch& b) { return b.Volume; });
  column("LdiBranchDepth", [](const ldi::Branch& b) { return b.Depth; });
  const std::vector<double> camera = { cam.Position[0], cam.Position[1], cam.Position[2],
    cam.FocalPoint[0], cam.FocalPoint[1], cam.FocalPoint[2], cam.ViewUp[0], cam.ViewUp[1],
    cam.ViewUp[2], cam.ViewAngle, cam.Parallel ? 1.0 : 0.0, cam.ParallelScale, cam.Near, cam.Far };
  fd->AddArray(Wrap<vtkDoubleArray>("Camera", camera));
}

std::string vtkLayeredDepthImageData::Load(
  vtkImageData* image, ldi::View& view, std::vector<ldi::Branch>& branches)
{
  if (!image)
    return "no image";
  std::string error;
  auto* fd = image->GetFieldData();
  auto* counts = vtkTypeUInt32Array::SafeDownCast(image->GetPointData()->GetArray("FragmentCount"));
  if (!counts)
    return "point array FragmentCount is missing (not the output of the LDI Reader or Explorer)";
  view.Counts.assign(counts->GetPointer(0), counts->GetPointer(0) + counts->GetNumberOfValues());
  Unwrap<vtkFloatArray>(fd, "FragmentDepth", view.Depth, error);
  Unwrap<vtkTypeUInt32Array>(fd, "FragmentBranch", view.BranchIds, error);
  Unwrap<vtkUnsignedShortArray>(fd, "FragmentNormal", view.Normals, error);
  Unwrap<vtkFloatArray>(fd, "FragmentScalar", view.Scalars, error, true);
  std::vector<double> camera, id, parent, sv, ev, sval, eval, pers, vol, depth;
  Unwrap<vtkDoubleArray>(fd, "Camera", camera, error);
  Unwrap<vtkDoubleArray>(fd, "LdiBranchId", id, error);
  Unwrap<vtkDoubleArray>(fd, "LdiBranchParent", parent, error);
  Unwrap<vtkDoubleArray>(fd, "LdiBranchSaddleVertex", sv, error);
  Unwrap<vtkDoubleArray>(fd, "LdiBranchExtremumVertex", ev, error);
  Unwrap<vtkDoubleArray>(fd, "LdiBranchSaddleValue", sval, error);
  Unwrap<vtkDoubleArray>(fd, "LdiBranchExtremumValue", eval, error);
  Unwrap<vtkDoubleArray>(fd, "LdiBranchPersistence", pers, error);
  Unwrap<vtkDoubleArray>(fd, "LdiBranchVolume", vol, error);
  Unwrap<vtkDoubleArray>(fd, "LdiBranchDepth", depth, error);
  if (!error.empty())
    return error;
  if (camera.size() != 14)
    return "field array Camera has the wrong size";
  const std::size_t nb = id.size();
  for (const auto* column : { &parent, &sv, &ev, &sval, &eval, &pers, &vol, &depth })
    if (column->size() != nb)
      return "branch columns differ in length";
  int dims[3];
  image->GetDimensions(dims);
  ldi::Camera& c = view.Cam;
  for (int a = 0; a < 3; ++a)
  {
    c.Position[a] = camera[std::size_t(a)];
    c.FocalPoint[a] = camera[std::size_t(3 + a)];
    c.ViewUp[a] = camera[std::size_t(6 + a)];
  }
  c.ViewAngle = camera[9];
  c.Parallel = camera[10] != 0;
  c.ParallelScale = camera[11];
  c.Near = camera[12];
  c.Far = camera[13];
  c.Width = dims[0];
  c.Height = dims[1];
  branches.resize(nb);
  for (std::size_t b = 0; b < nb; ++b)
    branches[b] = { std::int64_t(id[b]), std::int64_t(parent[b]), std::int64_t(sv[b]),
      std::int64_t(ev[b]), sval[b], eval[b], pers[b], std::int64_t(vol[b]),
      std::int32_t(depth[b]) };
  std::string problem = ldi::FindBranchProblem(branches);
  if (problem.empty())
    problem = ldi::FindViewProblem(view, nb);
  return problem;
}
