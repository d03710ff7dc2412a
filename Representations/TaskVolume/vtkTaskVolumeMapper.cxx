// SPDX-License-Identifier: BSD-3-Clause
#include "vtkTaskVolumeMapper.h"

#include "AutomaticBlockSize.h"
#include "MacroCells.h"
#include "RaySuiteImageQuad.h"
#include "RaySuiteVtkCamera.h"
#include "TaskVolumeRenderer.h"
#include "TupleValues.h"

#include "vtkColorTransferFunction.h"
#include "vtkDataArray.h"
#include "vtkDataArrayRange.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkMPI.h"
#include "vtkMPICommunicator.h"
#include "vtkMPIController.h"
#include "vtkMath.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkRenderer.h"
#include "vtkScalarsToColors.h"
#include "vtkSmartPointer.h"
#include "vtkStringArray.h"
#include "vtkTaskVolumeBrickReader.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkTaskVolumeMapper);

using namespace raysuite::tv;

struct vtkTaskVolumeMapper::Internals
{
  // The field as floats and its blocks, rebuilt when the input changes.
  vtkMTimeType Built = 0;
  int BuiltBlockSize = 0;
  TupleValues BuiltTuples; ///< the component (or magnitude) Values hold
  std::vector<float> Values;
  ScalarVolume Volume;
  /// The volume cut into blocks: one cut, or (block size 0) one per
  /// automatic block size, of which each frame takes one.
  std::vector<std::unique_ptr<VolumeBlocks>> Cuts;
  /// Macro cells of 8^3 cells for space leaping inside blocks, built with
  /// the blocks (null offline).
  std::unique_ptr<MacroCells> Macro;
  raysuite::ImageQuad Quad;
  std::vector<unsigned char> Rgba;
  std::vector<float> Depth;
  std::unique_ptr<RankGroup> Ranks; ///< under MPI with several ranks
  VolumeImage Picture;
  TaskVolumeRenderer::FrameMemory Memory; ///< the frame's buffers, kept for the next one
  // Offline: the brick file and this rank's bricks of it, kept between frames.
  std::shared_ptr<const BrickFileReader> BrickFile;
  std::vector<std::size_t> BrickList;
  std::unique_ptr<BrickCache> Bricks;

  /// Values, Volume, its macro cells and cuts for this input (rebuilt
  /// when it, its chosen tuple values or the block size changed); true
  /// when rebuilt. A null scalars: an empty piece.
  bool UseVolume(vtkImageData* image, vtkDataArray* scalars, const TupleValues& tuples,
    vtkMTimeType stamp, int blockSize);
  /// Rgba and Depth (the covered rectangle's) drawn into the renderer's
  /// tile at the rectangle; false when they could not be.
  bool Draw(vtkRenderer* renderer, const raysuite::VtkView& view, const int rectangle[4]);

  /// The input is a brick file's preview: this rank's bricks (those of its
  /// piece of the preview), opened once. Throws on a bad file.
  BrickCache* OfflineBricks(vtkImageData* preview)
  {
    auto* name = preview ? vtkStringArray::SafeDownCast(preview->GetFieldData()->GetAbstractArray(
                             vtkTaskVolumeBrickReader::FileArrayName()))
                         : nullptr;
    if (!name || name->GetNumberOfValues() == 0)
    {
      Bricks.reset();
      return nullptr;
    }
    const std::string path = name->GetValue(0);
    if (!BrickFile || BrickFile->Path() != path)
    {
      BrickFile = std::make_shared<const BrickFileReader>(path);
      Bricks.reset();
    }
    const BrickFileInfo& info = BrickFile->Info();
    int extent[6];
    preview->GetExtent(extent);
    std::vector<std::size_t> mine;
    if (preview->GetNumberOfPoints() > 0)
      for (std::int64_t k = 0; k < info.Count[2]; ++k)
        for (std::int64_t j = 0; j < info.Count[1]; ++j)
          for (std::int64_t i = 0; i < info.Count[0]; ++i)
          {
            // Brick (i, j, k) is preview cell (i, j, k); a flat axis has one.
            const std::int64_t at[3] = { i, j, k };
            bool inside = true;
            for (int a = 0; a < 3; ++a)
              inside = inside &&
                (extent[2 * a] == extent[2 * a + 1]
                    ? at[a] == extent[2 * a]
                    : at[a] >= extent[2 * a] && at[a] < extent[2 * a + 1]);
            if (inside)
              mine.push_back(std::size_t(i + info.Count[0] * (j + info.Count[1] * k)));
          }
    if (!Bricks || mine != BrickList)
    {
      BrickList = mine;
      Bricks = std::make_unique<BrickCache>(BrickFile, BrickList);
    }
    return Bricks.get();
  }
};

namespace
{
/// The MPI communicator of ParaView's global controller, when there are
/// several ranks.
MPI_Comm ParaViewRanks()
{
  auto* controller =
    vtkMPIController::SafeDownCast(vtkMultiProcessController::GetGlobalController());
  if (!controller || controller->GetNumberOfProcesses() < 2)
    return MPI_COMM_NULL;
  auto* communicator = vtkMPICommunicator::SafeDownCast(controller->GetCommunicator());
  return communicator && communicator->GetMPIComm() ? *communicator->GetMPIComm()->GetHandle()
                                                    : MPI_COMM_NULL;
}

/// The value per tuple ParaView's Volume shows for this array and display
/// (vtkImageVolumeRepresentation::UpdateMapperParameters hands the colour
/// map's vector mode and component to its volume mapper). Returns why it
/// cannot be rendered, or "".
std::string ChooseTupleValues(vtkDataArray* scalars, vtkVolumeProperty* property, TupleValues& out)
{
  out = TupleValues();
  out.Components = scalars->GetNumberOfComponents();
  if (out.Components == 1)
    return {};
  const std::string what = "a " + std::to_string(out.Components) + "-component array (" +
    (scalars->GetName() ? scalars->GetName() : "unnamed") + ")";
  if (!property->GetIndependentComponents())
    return "Task Volume renders one component or the magnitude of " + what +
      ", not its components mapped together: turn Map Scalars on and Multi Components Mapping and "
      "Use Separate Opacity Array off.";
  vtkColorTransferFunction* color = property->GetRGBTransferFunction(0);
  if (color->GetVectorMode() == vtkScalarsToColors::MAGNITUDE)
  {
    out.Magnitude = true;
    return {};
  }
  if (color->GetVectorMode() != vtkScalarsToColors::COMPONENT)
    return "Task Volume cannot show the values of " + what +
      " as RGB colours: colour by a component or the Magnitude.";
  out.Component = color->GetVectorComponent();
  if (out.Component < 0 || out.Component >= out.Components)
    return "Task Volume: component " + std::to_string(out.Component) + " of " + what +
      " does not exist.";
  return {};
}

/// One float per tuple of scalars as choice says, into out (VTK calls only
/// per array, not per value).
void CopyTupleValues(vtkDataArray* scalars, const TupleValues& choice, float* out)
{
  const std::size_t n = std::size_t(scalars->GetNumberOfTuples());
  auto asFloats = [&]
  {
    vtkNew<vtkFloatArray> copy; // other memory layouts and types
    copy->DeepCopy(scalars);
    choice.Extract(copy->GetPointer(0), n, out);
  };
  if (!scalars->HasStandardMemoryLayout())
    return asFloats();
  switch (scalars->GetDataType())
  {
    vtkTemplateMacro(
      choice.Extract(static_cast<const VTK_TT*>(scalars->GetVoidPointer(0)), n, out));
    default:
      asFloats();
  }
}
}

vtkTaskVolumeMapper::vtkTaskVolumeMapper()
  : Options(std::make_unique<TaskVolumeOptions>())
  , Internal(new Internals)
{
}

namespace
{
/// Sets a knob, and Modified() (a render) when it changed.
template <typename T>
void SetKnob(vtkObject* owner, T& knob, T value)
{
  if (knob != value)
  {
    knob = value;
    owner->Modified();
  }
}
} // namespace

#define RAYSUITE_TV_KNOB(Name, Type, Field, Lo, Hi)                                                \
  void vtkTaskVolumeMapper::Set##Name(Type value)                                                  \
  {                                                                                                \
    SetKnob(this, this->Options->Field,                                                            \
      decltype(this->Options->Field)(std::clamp<Type>(value, Lo, Hi)));                            \
  }                                                                                                \
  Type vtkTaskVolumeMapper::Get##Name() const                                                      \
  {                                                                                                \
    return Type(this->Options->Field);                                                             \
  }
RAYSUITE_TV_KNOB(TileSize, int, TileSize, 1, 8192)
RAYSUITE_TV_KNOB(SampleDistance, double, Ray.SampleDistance, 0.0, VTK_DOUBLE_MAX)
RAYSUITE_TV_KNOB(SkipEmptyBlocks, bool, SkipEmptyBlocks, false, true)
RAYSUITE_TV_KNOB(OpacityCulling, bool, OpacityCulling, false, true)
RAYSUITE_TV_KNOB(PriorityScheduling, bool, PriorityScheduling, false, true)
RAYSUITE_TV_KNOB(EarlyTermination, double, Ray.EarlyTermination, 0.5, 1.0)
#undef RAYSUITE_TV_KNOB

vtkTaskVolumeMapper::~vtkTaskVolumeMapper()
{
  this->SetTraceFile(nullptr);
}

namespace
{
using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point a, Clock::time_point b)
{
  return std::chrono::duration<double>(b - a).count();
}
/// Benchmark switches, read once: RAYSUITE_TASK_VOLUME_SPACE_LEAPING=0 turns
/// space leaping inside blocks off (for A/B runs of one build);
/// RAYSUITE_TASK_VOLUME_TIMES=file appends one JSON line per frame with the
/// seconds of each part of the mapper's frame (the frame breakdown of
/// Documentation/Benchmarks.md).
bool SpaceLeaping()
{
  static const bool on = []
  {
    const char* v = std::getenv("RAYSUITE_TASK_VOLUME_SPACE_LEAPING");
    return !(v && std::string(v) == "0");
  }();
  return on;
}
const char* TimesFile()
{
  static const char* path = std::getenv("RAYSUITE_TASK_VOLUME_TIMES");
  return path && *path ? path : nullptr;
}
}

namespace
{
/// The seconds of each part of the mapper's frame, for
/// RAYSUITE_TASK_VOLUME_TIMES.
struct FrameTimes
{
  Clock::time_point Start = Clock::now(), Prepared = Start, Tabled = Start, Rendered = Start,
                    Converted = Start;
  bool Rebuilt = false;

  /// One JSON line into TimesFile(), if set.
  void Report(std::uint64_t samples, int width, int height, bool leaping) const
  {
    if (!TimesFile())
      return;
    const Clock::time_point end = Clock::now();
    if (FILE* f = std::fopen(TimesFile(), "a"))
    {
      std::fprintf(f,
        "{\"frame\": %.6f, \"input\": %.6f, \"rebuilt\": %s, \"table\": %.6f, \"render\": %.6f, "
        "\"convert\": %.6f, \"quad\": %.6f, \"samples\": %llu, \"width\": %d, \"height\": %d, "
        "\"space_leaping\": %s}\n",
        Seconds(Start, end), Seconds(Start, Prepared), Rebuilt ? "true" : "false",
        Seconds(Prepared, Tabled), Seconds(Tabled, Rendered),
        Seconds(Rendered, Converted > Rendered ? Converted : Rendered),
        Converted > Rendered ? Seconds(Converted, end) : 0.0,
        static_cast<unsigned long long>(samples), width, height, leaping ? "true" : "false");
      std::fclose(f);
    }
  }
};

/// The display's transfer functions as one table over the opacity range.
TransferFunction TableOf(vtkVolumeProperty* property)
{
  vtkColorTransferFunction* color = property->GetRGBTransferFunction(0);
  vtkPiecewiseFunction* opacity = property->GetScalarOpacity(0);
  double range[2];
  opacity->GetRange(range);
  if (!(range[1] > range[0]))
    range[1] = range[0] + 1;
  std::vector<std::array<float, 4>> table(1024);
  for (std::size_t i = 0; i < table.size(); ++i)
  {
    const double x = range[0] + (range[1] - range[0]) * double(i) / double(table.size() - 1);
    double rgb[3];
    color->GetColor(x, rgb);
    table[i] = { float(rgb[0]), float(rgb[1]), float(rgb[2]), float(opacity->GetValue(x)) };
  }
  return TransferFunction(
    table, range[0], range[1], std::max(1e-9, property->GetScalarOpacityUnitDistance(0)));
}

/// The rectangle [x0, x1) x [y0, y1) of the picture's pixels that show
/// something (a byte of opacity), rows in parallel (alpha only); false:
/// transparent everywhere.
bool CoveredRectangle(const VolumeImage& picture, int rectangle[4])
{
  struct Covered
  {
    int X0 = INT_MAX, X1 = INT_MIN, Y0 = INT_MAX, Y1 = INT_MIN;
  };
  const int width = picture.Width;
  tbb::enumerable_thread_specific<Covered> covered;
  // Alpha rounds to a byte above 0 from here (255 a + 0.5 >= 1).
  const float visible = 0.5f / 255.f;
  tbb::parallel_for(tbb::blocked_range<int>(0, picture.Height),
    [&](const tbb::blocked_range<int>& rows)
    {
      Covered& mine = covered.local();
      for (int y = rows.begin(); y < rows.end(); ++y)
      {
        const float* alpha = &picture.Rgba[4 * std::size_t(y) * std::size_t(width) + 3];
        int first = 0, last = width - 1;
        while (first < width && !(alpha[4 * std::size_t(first)] >= visible))
          ++first;
        if (first == width)
          continue;
        while (!(alpha[4 * std::size_t(last)] >= visible))
          --last;
        mine.X0 = std::min(mine.X0, first), mine.X1 = std::max(mine.X1, last + 1);
        mine.Y0 = std::min(mine.Y0, y), mine.Y1 = std::max(mine.Y1, y + 1);
      }
    });
  rectangle[0] = INT_MAX, rectangle[1] = INT_MIN, rectangle[2] = INT_MAX, rectangle[3] = INT_MIN;
  for (const Covered& c : covered)
    rectangle[0] = std::min(rectangle[0], c.X0), rectangle[1] = std::max(rectangle[1], c.X1),
    rectangle[2] = std::min(rectangle[2], c.Y0), rectangle[3] = std::max(rectangle[3], c.Y1);
  return rectangle[1] > rectangle[0] && rectangle[3] > rectangle[2];
}

/// The rectangle's bytes (premultiplied colour, rounded half up: the values
/// are in [0, 1]) and window depths (of the first significant sample; 1
/// where nothing was, or just before it when distributed, so that IceT's
/// depth compositing keeps the faint colour), rows in parallel.
void ConvertRectangle(const VolumeImage& picture, const int rectangle[4],
  const raysuite::VtkView& view, bool distributed, std::vector<unsigned char>& rgba,
  std::vector<float>& depths)
{
  const raysuite::PixelCamera& camera = view.Camera;
  const raysuite::PixelCamera::Frame frame = camera.MakeFrame();
  const int width = picture.Width;
  const int cw = rectangle[1] - rectangle[0], ch = rectangle[3] - rectangle[2];
  const std::size_t pixels = std::size_t(cw) * std::size_t(ch);
  rgba.resize(4 * pixels);
  depths.resize(pixels);
  tbb::parallel_for(tbb::blocked_range<int>(0, ch),
    [&](const tbb::blocked_range<int>& rows)
    {
      for (int row = rows.begin(); row < rows.end(); ++row)
        for (int col = 0; col < cw; ++col)
        {
          const int x = rectangle[0] + col, y = rectangle[2] + row;
          const std::size_t p = std::size_t(y) * std::size_t(width) + std::size_t(x);
          const std::size_t q = std::size_t(row) * std::size_t(cw) + std::size_t(col);
          for (int c = 0; c < 4; ++c)
            rgba[4 * q + std::size_t(c)] = static_cast<unsigned char>(
              255.f * std::clamp(picture.Rgba[4 * p + std::size_t(c)], 0.f, 1.f) + 0.5f);
          // Nothing significant: at the far plane, or (distributed) just before
          // it, so that IceT's depth compositing keeps the faint colour.
          float depth = distributed && rgba[4 * q + 3] > 0 ? 1.f - 1e-6f : 1.f;
          if (picture.Depth[p] < INFINITY)
          {
            double o[3], d[3];
            camera.Ray(frame, x, y, o, d);
            const double point[3] = { o[0] + picture.Depth[p] * d[0],
              o[1] + picture.Depth[p] * d[1], o[2] + picture.Depth[p] * d[2] };
            depth = float(raysuite::WindowDepth(view.WorldToNdc, point));
          }
          depths[q] = depth;
        }
    });
}
} // namespace

bool vtkTaskVolumeMapper::Internals::UseVolume(vtkImageData* image, vtkDataArray* scalars,
  const TupleValues& tuples, vtkMTimeType stamp, int blockSize)
{
  if (stamp == Built && tuples == BuiltTuples && blockSize == BuiltBlockSize && !Cuts.empty())
    return false;
  Volume = ScalarVolume();
  Values.clear();
  if (image) // an empty piece keeps ParaView's spacing too (the sample distance)
  {
    std::copy_n(image->GetOrigin(), 3, Volume.Origin.begin());
    std::copy_n(image->GetSpacing(), 3, Volume.Spacing.begin());
  }
  if (scalars)
  {
    int dims[3], extent[6];
    image->GetDimensions(dims);
    image->GetExtent(extent);
    Values.resize(std::size_t(image->GetNumberOfPoints()));
    CopyTupleValues(scalars, tuples, Values.data());
    for (int a = 0; a < 3; ++a)
    {
      // VTK's extents are global indices: the pieces of all ranks agree.
      Volume.Dims[a] = dims[a];
      Volume.Offset[a] = extent[2 * a];
    }
    Volume.Values = Values.data();
  }
  Cuts.clear();
  Macro = std::make_unique<MacroCells>(Volume, 8);
  if (blockSize == 0)
    for (const std::int64_t size : AutomaticBlockSizes)
      Cuts.push_back(std::make_unique<VolumeBlocks>(Volume, size));
  else
    Cuts.push_back(std::make_unique<VolumeBlocks>(Volume, blockSize));
  Built = stamp;
  BuiltTuples = tuples;
  BuiltBlockSize = blockSize;
  return true;
}

bool vtkTaskVolumeMapper::Internals::Draw(
  vtkRenderer* renderer, const raysuite::VtkView& view, const int rectangle[4])
{
  // The rectangle's picture over the rectangle alone: a viewport of its size
  // where it lies in the renderer's (the quad covers its viewport).
  auto* window = vtkOpenGLRenderWindow::SafeDownCast(renderer->GetRenderWindow());
  if (!window)
    return false;
  const int cw = rectangle[1] - rectangle[0], ch = rectangle[3] - rectangle[2];
  vtkOpenGLState* state = window->GetState();
  vtkOpenGLState::ScopedglViewport viewport(state);
  state->vtkglViewport(view.Origin[0] + rectangle[0], view.Origin[1] + rectangle[2], cw, ch);
  return Quad.Draw(renderer, cw, ch, Rgba.data(), Depth.data());
}

void vtkTaskVolumeMapper::Render(vtkRenderer* renderer, vtkVolume* volume)
{
  FrameTimes times;
  Internals& in = *this->Internal;
  const MPI_Comm world = this->Distributed ? ParaViewRanks() : MPI_COMM_NULL;
  if (world != MPI_COMM_NULL && !in.Ranks)
    in.Ranks = std::make_unique<RankGroup>(world); // collective, like every frame
  const bool distributed = world != MPI_COMM_NULL;

  // A rank without data still takes part in a distributed frame.
  vtkImageData* image = vtkImageData::SafeDownCast(this->GetInput());
  BrickCache* offline = nullptr;
  try
  {
    offline = in.OfflineBricks(image);
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Task Volume: " << e.what());
    if (!distributed)
      return; // (under MPI every rank must still take part: rendered as empty)
  }
  vtkDataArray* scalars = nullptr;
  if (!offline && image && image->GetNumberOfPoints() > 0)
  {
    int cellFlag = 0;
    scalars = this->GetScalars(
      image, this->ScalarMode, this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
    if (!scalars || cellFlag)
    {
      vtkErrorMacro("Task Volume needs point scalars to render (pick a point array to colour by).");
      scalars = nullptr;
    }
  }
  TupleValues tuples;
  if (scalars)
  {
    const std::string problem = ChooseTupleValues(scalars, volume->GetProperty(), tuples);
    if (!problem.empty())
    {
      vtkErrorMacro(<< problem);
      scalars = nullptr; // nothing rendered (under MPI an empty piece)
    }
  }
  if (!scalars && !offline && !distributed)
    return;
  const vtkMTimeType stamp = scalars ? std::max(image->GetMTime(), scalars->GetMTime()) : 0;
  times.Rebuilt = in.UseVolume(image, scalars, tuples, stamp, this->BlockSize);
  times.Prepared = Clock::now();
  vtkVolumeProperty* property = volume->GetProperty();
  const TransferFunction tf = TableOf(property);
  times.Tabled = Clock::now();

  raysuite::VtkView view;
  if (!raysuite::ViewOf(renderer, view))
    return; // the same on every rank
  const raysuite::PixelCamera& camera = view.Camera;
  const int width = camera.Width, height = camera.Height;

  TaskVolumeOptions options =
    *this->Options; // 0 sample distance: the core takes the smallest spacing
  options.Ray.Shading = property->GetShade(0) != 0;
  options.Ray.Ambient = float(property->GetAmbient(0));
  options.Ray.Diffuse = float(property->GetDiffuse(0));
  options.Ray.Specular = float(property->GetSpecular(0));
  options.Ray.SpecularPower = float(property->GetSpecularPower(0));
  if (this->TraceFile && *this->TraceFile)
    options.TraceFile = this->TraceFile;
  if (!offline && SpaceLeaping())
    options.Ray.Leap = in.Macro.get();
  VolumeCounters counters;
  VolumeImage& picture = in.Picture; // kept: no new 40 MB of pages per 1080p frame
  try
  {
    const RankGroup* ranks = distributed ? in.Ranks.get() : nullptr;
    if (offline)
      TaskVolumeRenderer(*offline, tf, ranks)
        .Render(camera, options, picture, &counters, &in.Memory);
    else
    {
      std::vector<const VolumeBlocks*> cuts;
      for (const auto& cut : in.Cuts)
        cuts.push_back(cut.get());
      const VolumeBlocks& blocks = *cuts[cuts.size() > 1 ? AutomaticBlockSize(cuts, tf, ranks) : 0];
      TaskVolumeRenderer(in.Volume, blocks, tf, ranks)
        .Render(camera, options, picture, &counters, &in.Memory);
    }
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro("Task Volume: " << e.what());
    return;
  }
  const std::uint64_t work[NumberOfFrameCounters] = { counters.BlocksVisible,
    counters.BlocksSkippedEmpty, counters.RenderTasks, counters.RenderTasksCancelled,
    counters.Samples, counters.GradientEvaluations, counters.CompositeSteps, counters.BytesSent,
    counters.BlocksLoaded, counters.BytesRead };
  std::copy(work, work + NumberOfFrameCounters, this->FrameCounters);
  times.Rendered = Clock::now();
  auto report = [&] { times.Report(counters.Samples, width, height, options.Ray.Leap != nullptr); };
  if (picture.Rgba.empty())
    return report(); // another rank draws the picture

  // Premultiplied colour in bytes and window depths only over the rectangle
  // of the pixels that show something, and only that rectangle goes to the
  // quad, drawn in a viewport of its own (a 1080p picture of a head covers
  // some 40% of the window: the rest was converted and uploaded for nothing).
  int rectangle[4];
  if (!CoveredRectangle(picture, rectangle))
  {
    times.Converted = Clock::now();
    return report(); // transparent everywhere: nothing to draw
  }
  ConvertRectangle(picture, rectangle, view, distributed, in.Rgba, in.Depth);
  times.Converted = Clock::now();
  if (!in.Draw(renderer, view, rectangle))
    vtkErrorMacro("Task Volume: the compositing shader did not compile.");
  report();
}

void vtkTaskVolumeMapper::SetWholeBounds(const double bounds[6])
{
  if (!std::equal(bounds, bounds + 6, this->WholeBounds))
  {
    std::copy(bounds, bounds + 6, this->WholeBounds);
    this->Modified();
  }
}

double* vtkTaskVolumeMapper::GetBounds()
{
  if (this->Distributed && vtkMath::AreBoundsInitialized(this->WholeBounds))
  {
    std::copy(this->WholeBounds, this->WholeBounds + 6, this->Bounds);
    return this->Bounds;
  }
  return this->Superclass::GetBounds();
}

void vtkTaskVolumeMapper::ReleaseGraphicsResources(vtkWindow* window)
{
  this->Internal->Quad.Release(window);
  this->Superclass::ReleaseGraphicsResources(window);
}

void vtkTaskVolumeMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "BlockSize: " << this->BlockSize << "\n"
     << indent << "TileSize: " << this->GetTileSize() << "\n"
     << indent << "SampleDistance: " << this->GetSampleDistance() << "\n"
     << indent << "EarlyTermination: " << this->GetEarlyTermination() << "\n";
}
