// SPDX-License-Identifier: BSD-3-Clause
#include "vtkContourTreeSegmentation.h"

#include "Core/ContourTreeSegmentation.h"
#include "vtkArrayColumn.h"
#include "vtkContourTreeFieldData.h"
#include "vtkControllerBlockExchange.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDataArrayRange.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStringArray.h"
#include "vtkTable.h"
#include "vtkTypeUInt32Array.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnsignedShortArray.h"

#include <algorithm>
#include <chrono>
#include <functional>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkContourTreeSegmentation);

using raysuite::ctdi::ContourTreeSegmentation;
using raysuite::ctdi::GridTopology;

namespace
{

/// The smallest unsigned array type that holds ids up to maxId.
vtkSmartPointer<vtkDataArray> IdArray(const char* name, vtkIdType n, std::uint64_t maxId)
{
  vtkSmartPointer<vtkDataArray> a;
  if (maxId <= 0xff)
    a = vtkSmartPointer<vtkUnsignedCharArray>::New();
  else if (maxId <= 0xffff)
    a = vtkSmartPointer<vtkUnsignedShortArray>::New();
  else
    a = vtkSmartPointer<vtkTypeUInt32Array>::New();
  a->SetName(name);
  a->SetNumberOfTuples(n);
  return a;
}

template <typename F>
void FillIds(vtkDataArray* a, F&& id)
{
  const vtkIdType n = a->GetNumberOfTuples();
  auto fill = [&](auto* typed)
  {
    auto* p = typed->GetPointer(0);
    using T = std::remove_pointer_t<decltype(p)>;
    for (vtkIdType i = 0; i < n; ++i)
      p[i] = T(id(i));
  };
  if (auto* c = vtkUnsignedCharArray::SafeDownCast(a))
    fill(c);
  else if (auto* s = vtkUnsignedShortArray::SafeDownCast(a))
    fill(s);
  else
    fill(vtkTypeUInt32Array::SafeDownCast(a));
}

using Segmentation = raysuite::ctdi::ContourTreeSegmentation;
using ProgressFn = raysuite::ctdi::ContourTreeSegmentation::Progress;
using PositionOf = std::function<void(std::uint32_t, double[3])>;

raysuite::ctdi::SimplificationOptions OptionsOf(vtkContourTreeSegmentation* f)
{
  using Options = raysuite::ctdi::SimplificationOptions;
  Options options;
  options.MaximumBranches = std::size_t(f->GetMaximumBranches());
  options.SortBy = f->GetSortBy() == vtkContourTreeSegmentation::VOLUME
    ? Options::Measure::Volume
    : Options::Measure::Persistence;
  options.PersistenceThreshold = f->GetPersistenceThreshold();
  options.PersistenceIsRelative =
    f->GetPersistenceThresholdMode() == vtkContourTreeSegmentation::RELATIVE;
  options.VolumeThreshold = std::uint64_t(f->GetVolumeThreshold());
  options.SelectRange = f->GetSelectValueRange();
  options.RangeLow = f->GetValueRange()[0];
  options.RangeHigh = f->GetValueRange()[1];
  return options;
}

/// One rank: the whole field is the input.
Segmentation SegmentWhole(vtkImageData* input, vtkDataArray* field,
  const raysuite::ctdi::SimplificationOptions& options, const ProgressFn& progress)
{
  int e[6];
  input->GetExtent(e);
  const GridTopology grid(e[1] - e[0] + 1, e[3] - e[2] + 1, e[5] - e[4] + 1);
  switch (field->GetDataType())
  {
    vtkTemplateMacro(return Segmentation::Compute(
      static_cast<const VTK_TT*>(field->GetVoidPointer(0)), grid, options, progress));
    default:
      throw std::invalid_argument(
        std::string("unsupported scalar type ") + field->GetDataTypeAsString());
  }
}

/// Several ranks: each its own piece, glued through the boundary trees
/// (no rank holds more of the field than its piece).
Segmentation SegmentBlock(vtkMultiProcessController* controller, vtkImageData* input,
  vtkDataArray* field, const int whole[6], const raysuite::ctdi::SimplificationOptions& options,
  const ProgressFn& progress)
{
  int piece[6];
  input->GetExtent(piece);
  if (input->GetNumberOfPoints() == 0)
    piece[1] = piece[0] - 1; // an empty piece, whatever extent it claims
  const auto block = raysuite::ctdi::GridBlock::FromExtents(whole, piece);
  vtkControllerBlockExchange exchange(controller);
  // A rank without points may have no array at all: any type serves it.
  switch (field ? field->GetDataType() : VTK_FLOAT)
  {
    vtkTemplateMacro(return Segmentation::ComputeBlock(
      field ? static_cast<const VTK_TT*>(field->GetVoidPointer(0)) : nullptr, block, exchange,
      options, progress));
    default:
      throw std::invalid_argument(
        std::string("unsupported scalar type ") + field->GetDataTypeAsString());
  }
}

/// BranchId, UnsimplifiedBranchId and ArcId of every vertex of the piece.
void LabelVertices(const Segmentation& s, vtkImageData* image)
{
  const vtkIdType n = image->GetNumberOfPoints();
  const auto& branches = s.Decomposition.Branches;
  const std::uint64_t maxBranch = branches.empty() ? 0 : branches.size() - 1;
  const std::uint64_t maxKept = s.Simplification.Representative.empty()
    ? 0
    : *std::max_element(
        s.Simplification.Representative.begin(), s.Simplification.Representative.end());
  auto branchId = IdArray("BranchId", n, maxKept);
  FillIds(branchId, [&](vtkIdType p) { return s.SimplifiedBranch(std::uint32_t(p)); });
  auto unsimplified = IdArray("UnsimplifiedBranchId", n, maxBranch);
  FillIds(unsimplified, [&](vtkIdType p) { return s.UnsimplifiedBranch(std::uint32_t(p)); });
  auto arcId = IdArray("ArcId", n, s.Tree.Superarcs.empty() ? 0 : s.Tree.Superarcs.size() - 1);
  FillIds(arcId, [&](vtkIdType p) { return s.ArcOf(std::uint32_t(p)); });
  image->GetPointData()->AddArray(branchId);
  image->GetPointData()->AddArray(unsimplified);
  image->GetPointData()->AddArray(arcId);
  image->GetPointData()->SetActiveScalars("BranchId");
}

/// How many ranks held part of the field, and per rank what it held,
/// exchanged and took (the same table on every rank).
void StoreRankFigures(vtkMultiProcessController* controller, vtkImageData* input,
  const Segmentation& s, double seconds, vtkFieldData* fd)
{
  const int ranks = controller ? controller->GetNumberOfProcesses() : 1;
  int held = input->GetNumberOfPoints() > 0 ? 1 : 0, holders = held;
  if (controller)
    controller->AllReduce(&held, &holders, 1, vtkCommunicator::SUM_OP);
  auto pieces = vtkSmartPointer<vtkIntArray>::New();
  pieces->SetName("ContourTreeInputPieces");
  pieces->InsertNextValue(holders);
  fd->AddArray(pieces);
  const char* names[] = { "Vertices", "BoundaryVertices", "ReceivedVertices", "BytesMoved",
    "Seconds" };
  const double mine[5] = { double(controller ? s.Counters.Vertices
                                             : std::uint64_t(input->GetNumberOfPoints())),
    double(s.Counters.BoundaryVertices), double(s.Counters.ReceivedVertices),
    double(s.Counters.BytesMoved), seconds };
  auto table = vtkSmartPointer<vtkDoubleArray>::New();
  table->SetName("ContourTreeRankCounters");
  table->SetNumberOfComponents(5);
  for (int c = 0; c < 5; ++c)
    table->SetComponentName(c, names[c]);
  table->SetNumberOfTuples(ranks);
  if (controller)
    controller->AllGather(mine, table->GetPointer(0), 5);
  else
    std::copy(mine, mine + 5, table->GetPointer(0));
  fd->AddArray(table);
  // CPU time of this process per step (ContourTreeSteps names them).
  fd->AddArray(vtkArrayColumn<vtkDoubleArray>("ContourTreeCpuSeconds", s.StepCpuSeconds.size(),
    [&](std::size_t i) { return s.StepCpuSeconds[i]; }));
}

/// Port 1: the branch table, with saddle and extremum positions.
void WriteBranchTable(const Segmentation& s, const PositionOf& position, vtkTable* table)
{
  for (const auto& column : vtkContourTreeFieldData::BranchColumns(s))
    table->AddColumn(column);
  const auto& branches = s.Decomposition.Branches;
  const std::size_t nb = branches.size();
  for (const char* which : { "Saddle", "Extremum" })
  {
    auto p = vtkSmartPointer<vtkDoubleArray>::New();
    p->SetName((std::string(which) + "Position").c_str());
    p->SetNumberOfComponents(3);
    p->SetNumberOfTuples(vtkIdType(nb));
    for (std::size_t b = 0; b < nb; ++b)
    {
      double xyz[3];
      const auto node = which[0] == 'S' ? branches[b].Saddle : branches[b].Extremum;
      position(s.Tree.Supernodes[node], xyz);
      p->SetTuple(vtkIdType(b), xyz);
    }
    table->AddColumn(p);
  }
}

/// Port 2: critical points and superarcs.
void WriteTree(const Segmentation& s, const PositionOf& position, vtkPolyData* treeOut)
{
  const std::size_t ns = s.Tree.Supernodes.size(), na = s.Tree.Superarcs.size();
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(vtkIdType(ns));
  std::vector<int> up(ns, 0), down(ns, 0);
  for (const auto& a : s.Tree.Superarcs)
  {
    ++up[a.Low];
    ++down[a.High];
  }
  auto verts = vtkSmartPointer<vtkCellArray>::New();
  for (std::size_t i = 0; i < ns; ++i)
  {
    double xyz[3];
    position(s.Tree.Supernodes[i], xyz);
    points->SetPoint(vtkIdType(i), xyz);
    const vtkIdType id = vtkIdType(i);
    verts->InsertNextCell(1, &id);
  }
  auto lines = vtkSmartPointer<vtkCellArray>::New();
  for (const auto& a : s.Tree.Superarcs)
  {
    const vtkIdType ends[2] = { vtkIdType(a.Low), vtkIdType(a.High) };
    lines->InsertNextCell(2, ends);
  }
  treeOut->SetPoints(points);
  treeOut->SetVerts(verts);
  treeOut->SetLines(lines);
  auto* pd = treeOut->GetPointData();
  pd->AddArray(vtkArrayColumn<vtkIdTypeArray>(
    "VertexId", ns, [&](std::size_t i) { return vtkIdType(s.Tree.Supernodes[i]); }));
  pd->AddArray(vtkArrayColumn<vtkDoubleArray>(
    "Value", ns, [&](std::size_t i) { return s.SupernodeValues[i]; }));
  // 0 minimum, 1 join saddle (several arcs above), 2 split saddle (several
  // below), 3 maximum; a vertex with several arcs on both sides counts as
  // a join saddle.
  pd->AddArray(vtkArrayColumn<vtkIntArray>("CriticalType", ns,
    [&](std::size_t i) {
      return down[i] == 0 ? 0 : up[i] == 0 ? 3 : up[i] > 1 ? 1 : 2;
    }));
  pd->AddArray(vtkArrayColumn<vtkIdTypeArray>("BranchId", ns,
    [&](std::size_t i)
    { return vtkIdType(s.Simplification.Representative[s.Decomposition.SupernodeBranch[i]]); }));
  // Cell data: the vertices come first, then the lines.
  auto* cd = treeOut->GetCellData();
  cd->AddArray(vtkArrayColumn<vtkIdTypeArray>(
    "ArcId", ns + na, [&](std::size_t c) { return c < ns ? vtkIdType(-1) : vtkIdType(c - ns); }));
  cd->AddArray(vtkArrayColumn<vtkIdTypeArray>("BranchId", ns + na,
    [&](std::size_t c)
    {
      const std::uint32_t b =
        c < ns ? s.Decomposition.SupernodeBranch[c] : s.Decomposition.SuperarcBranch[c - ns];
      return vtkIdType(s.Simplification.Representative[b]);
    }));
}

} // namespace

vtkContourTreeSegmentation::vtkContourTreeSegmentation()
{
  const raysuite::ctdi::SimplificationOptions defaults;
  this->MaximumBranches = int(defaults.MaximumBranches);
  this->PersistenceThreshold = defaults.PersistenceThreshold;
  this->VolumeThreshold = vtkIdType(defaults.VolumeThreshold);
  this->SelectValueRange = defaults.SelectRange;
  this->SetNumberOfOutputPorts(3);
  this->SetController(vtkMultiProcessController::GetGlobalController());
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, vtkDataSetAttributes::SCALARS);
}

vtkContourTreeSegmentation::~vtkContourTreeSegmentation()
{
  this->SetController(nullptr);
}

void vtkContourTreeSegmentation::SetController(vtkMultiProcessController* c)
{
  vtkSetObjectBodyMacro(Controller, vtkMultiProcessController, c);
}

int vtkContourTreeSegmentation::FillOutputPortInformation(int port, vtkInformation* info)
{
  if (port == 0)
    info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkImageData");
  else if (port == 1)
    info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkTable");
  else
    info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkPolyData");
  return 1;
}

int vtkContourTreeSegmentation::RequestInformation(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkInformation* in = inputVector[0]->GetInformationObject(0);
  vtkInformation* out = outputVector->GetInformationObject(0);
  for (auto* key : { vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT() })
    if (in->Has(key))
      out->CopyEntry(in, key);
  for (auto* key :
    { vtkDataObject::SPACING(), vtkDataObject::ORIGIN(), vtkDataObject::DIRECTION() })
    if (in->Has(key))
      out->CopyEntry(in, key);
  out->Set(vtkAlgorithm::CAN_PRODUCE_SUB_EXTENT(), 1);
  return 1;
}

int vtkContourTreeSegmentation::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  // The image port asks for a piece; the table and tree ports need no
  // particular one: every rank ends with the whole tree.
  vtkInformation* in = inputVector[0]->GetInformationObject(0);
  vtkInformation* out = outputVector->GetInformationObject(0);
  if (out->Has(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT()))
    in->CopyEntry(out, vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT());
  else if (in->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
    in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(),
      in->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()), 6);
  return 1;
}

int vtkContourTreeSegmentation::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkImageData* input = vtkImageData::GetData(inputVector[0]);
  vtkImageData* image = vtkImageData::GetData(outputVector, 0);
  vtkMultiProcessController* controller =
    (this->Controller && this->Controller->GetNumberOfProcesses() > 1) ? this->Controller : nullptr;
  const int rank = controller ? controller->GetLocalProcessId() : 0;

  // Validate on every rank and agree, so that no rank waits in a collective
  // another one skipped.
  vtkDataArray* scalars = nullptr;
  const std::string error = this->CheckInput(input, inputVector, scalars);
  int bad = error.empty() ? 0 : 1, anyBad = bad;
  if (controller)
    controller->AllReduce(&bad, &anyBad, 1, vtkCommunicator::LOGICAL_OR_OP);
  if (anyBad)
  {
    vtkErrorMacro(<< (error.empty() ? "Another rank rejected its piece of the input." : error));
    return 0;
  }
  int whole[6];
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  if (controller && inInfo->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
    inInfo->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole);
  else
    input->GetExtent(whole); // one rank segments what it has
  if (input->GetNumberOfPoints() == 0 && !controller)
  {
    image->ShallowCopy(input);
    return 1;
  }

  this->UpdateProgress(0.0);
  const auto start = std::chrono::steady_clock::now();
  ContourTreeSegmentation s;
  const std::string name = scalars && scalars->GetName() ? scalars->GetName() : "";
  try
  {
    const auto options = OptionsOf(this);
    const ProgressFn progress = [this](double f, const char*) { this->UpdateProgress(0.9 * f); };
    s = controller ? SegmentBlock(controller, input, scalars, whole, options, progress)
                   : SegmentWhole(input, scalars, options, progress);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Contour Tree Segmentation of '" << name << "' failed: " << e.what());
    return 0;
  }
  const double seconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // Port 0: the local piece with its vertex labels and the tree in field
  // data (what a depth-image writer downstream needs).
  image->ShallowCopy(input);
  LabelVertices(s, image);
  this->UpdateProgress(0.95);
  vtkContourTreeFieldData::Store(s, name, image->GetFieldData());
  StoreRankFigures(controller, input, s, seconds, image->GetFieldData());
  if (rank == 0) // table and tree once, on rank 0
  {
    const GridTopology grid(
      whole[1] - whole[0] + 1, whole[3] - whole[2] + 1, whole[5] - whole[4] + 1);
    auto position = [&](std::uint32_t v, double xyz[3])
    {
      std::int64_t i, j, k;
      grid.Coordinates(v, i, j, k);
      const double ijk[3] = { double(i + whole[0]), double(j + whole[2]), double(k + whole[4]) };
      input->TransformContinuousIndexToPhysicalPoint(ijk, xyz);
    };
    WriteBranchTable(s, position, vtkTable::GetData(outputVector, 1));
    WriteTree(s, position, vtkPolyData::GetData(outputVector, 2));
  }
  this->UpdateProgress(1.0);
  return 1;
}

std::string vtkContourTreeSegmentation::CheckInput(
  vtkImageData* input, vtkInformationVector** inputVector, vtkDataArray*& scalars)
{
  scalars = input ? this->GetInputArrayToProcess(0, inputVector) : nullptr;
  if (input && !scalars)
  {
    // Nothing selected (e.g. a proxy created before its input's arrays were
    // known): the active scalars, else the first one-component array.
    scalars = input->GetPointData()->GetScalars();
    for (int i = 0; !scalars && i < input->GetPointData()->GetNumberOfArrays(); ++i)
    {
      vtkDataArray* a = input->GetPointData()->GetArray(i);
      if (a && a->GetNumberOfComponents() == 1)
        scalars = a;
    }
  }
  if (!input)
    return "Contour Tree Segmentation needs image data (vtkImageData) as input.";
  if (!scalars && input->GetNumberOfPoints() > 0)
    return "Contour Tree Segmentation: no point scalar array selected (Scalars property).";
  if (scalars && scalars->GetNumberOfComponents() != 1)
    return std::string("Contour Tree Segmentation needs a one-component array; '") +
      (scalars->GetName() ? scalars->GetName() : "") + "' has " +
      std::to_string(scalars->GetNumberOfComponents()) +
      " (compute a magnitude or pick a component with the Calculator first).";
  if (scalars && scalars->GetNumberOfTuples() != input->GetNumberOfPoints())
    return "Contour Tree Segmentation: the scalar array has " +
      std::to_string(scalars->GetNumberOfTuples()) + " values for " +
      std::to_string(input->GetNumberOfPoints()) + " grid points.";
  return {};
}

void vtkContourTreeSegmentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "MaximumBranches: " << this->MaximumBranches << "\n"
     << indent << "SortBy: " << this->SortBy << "\n"
     << indent << "PersistenceThreshold: " << this->PersistenceThreshold
     << (this->PersistenceThresholdMode == RELATIVE ? " (relative)" : " (absolute)") << "\n"
     << indent << "VolumeThreshold: " << this->VolumeThreshold << "\n"
     << indent << "SelectValueRange: " << this->SelectValueRange << " [" << this->ValueRange[0]
     << ", " << this->ValueRange[1] << "]\n";
}
