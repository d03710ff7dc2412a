// SPDX-License-Identifier: BSD-3-Clause
/**
 * @class vtkContourTreeDepthImageWriter
 * @brief Writes layered depth images of a contour-tree segmentation to an
 * HDF5 bundle (.ctdi, thesis 4.5 and 4.6).
 *
 * Input: the image output of vtkContourTreeSegmentation (point arrays
 * BranchId and ArcId, the tree in field data, the segmented scalars). Each
 * pixel's ray is traversed voxel by voxel; every change of branch along it
 * is a fragment (depth, branch, normal, optionally the value). Cameras: a
 * view fitted to the volume like ParaView's Reset Camera (default), the
 * given camera (pvpython: copy the view's), or an orbit of N cameras around
 * the given camera's focal point. With WriteAllTimeSteps every time step of
 * the input goes into the one file, unless the data comes from a trivial
 * producer (Catalyst's adaptor, a TrivialProducer in a script): that holds
 * one step only, so its current step is written. In situ, TimeStepsPerBundle
 * N > 0 makes every write append the input's current step (its own data) to
 * the open bundle, which is complete (closed, data.csv written) after N
 * steps; the next write starts a new one, a changed FileName closes the open
 * bundle first and deleting the writer closes a partial one. A Cinema Spec D `data.csv` index is
 * written next to the file. With data over several MPI ranks, each rank
 * renders the fragments of its own block (its piece's cells, each cell on
 * one rank: the lowest whose piece holds it) for the whole image, rank 0
 * gathers the fragments only (never the field), merges them per pixel in
 * depth order (dropping a block's entry fragment where the ray did not
 * change branch there) and writes: the same bundle as one rank's.
 */
#ifndef vtkContourTreeDepthImageWriter_h
#define vtkContourTreeDepthImageWriter_h

#include "RaySuiteContourTreeDepthImagesModule.h"
#include "vtkWriter.h"

#include <memory>
#include <string>

class vtkMultiProcessController;

class RAYSUITECONTOURTREEDEPTHIMAGES_EXPORT vtkContourTreeDepthImageWriter : public vtkWriter
{
public:
  static vtkContourTreeDepthImageWriter* New();
  vtkTypeMacro(vtkContourTreeDepthImageWriter, vtkWriter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);

  enum CameraModes
  {
    FIT = 0,   ///< ParaView's default view direction, fitted to the volume
    GIVEN = 1, ///< the Camera* properties
    ORBIT = 2  ///< OrbitCameras around CameraFocalPoint about CameraViewUp
  };
  vtkSetClampMacro(CameraMode, int, FIT, ORBIT);
  vtkGetMacro(CameraMode, int);
  vtkSetVector3Macro(CameraPosition, double);
  vtkGetVector3Macro(CameraPosition, double);
  vtkSetVector3Macro(CameraFocalPoint, double);
  vtkGetVector3Macro(CameraFocalPoint, double);
  vtkSetVector3Macro(CameraViewUp, double);
  vtkGetVector3Macro(CameraViewUp, double);
  vtkSetClampMacro(CameraViewAngle, double, 0.1, 179.0);
  vtkGetMacro(CameraViewAngle, double);
  vtkSetMacro(CameraParallelProjection, bool);
  vtkGetMacro(CameraParallelProjection, bool);
  vtkSetClampMacro(CameraParallelScale, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(CameraParallelScale, double);
  vtkSetClampMacro(OrbitCameras, int, 1, 360);
  vtkGetMacro(OrbitCameras, int);

  /// Image size of every view (default 1920 x 1080).
  vtkSetVector2Macro(Resolution, int);
  vtkGetVector2Macro(Resolution, int);
  /// Fragments per pixel at most.
  vtkSetClampMacro(MaximumLayers, int, 1, 65535);
  vtkGetMacro(MaximumLayers, int);
  /// Sampling step inside voxels whose corners are in different branches, in voxels.
  vtkSetClampMacro(SubCellStep, double, 0.001, 1.0);
  vtkGetMacro(SubCellStep, double);
  /// Also store each fragment's scalar value.
  vtkSetMacro(StoreScalars, bool);
  vtkGetMacro(StoreScalars, bool);
  /// Depth as float32 instead of 16-bit fixed point over [near, far].
  vtkSetMacro(FloatDepth, bool);
  vtkGetMacro(FloatDepth, bool);
  /// zlib level of the datasets (thesis: 6).
  vtkSetClampMacro(DeflateLevel, int, 0, 9);
  vtkGetMacro(DeflateLevel, int);
  /// Every time step of the input into the one file (else the current one).
  vtkSetMacro(WriteAllTimeSteps, bool);
  vtkGetMacro(WriteAllTimeSteps, bool);
  /// In situ: 0 (default) writes a bundle per write; N > 0 appends the
  /// current step of each write to the open bundle, closed after N steps.
  vtkSetClampMacro(TimeStepsPerBundle, int, 0, VTK_INT_MAX);
  vtkGetMacro(TimeStepsPerBundle, int);
  /// Time steps in the bundle now open for appending (rank 0; 0: none open).
  int GetOpenBundleTimeSteps() const;
  /// Closes a bundle left open by TimeStepsPerBundle (fewer steps than N)
  /// and writes its data.csv; nothing when none is open. Call it (Catalyst:
  /// writer.InvokeCommand("CloseBundle")) at the end of the run, before
  /// MPI and HDF5 shut down. Not collective: only rank 0 holds the file.
  void CloseBundle();
  /// Write data.csv (Cinema Spec D) next to the file.
  vtkSetMacro(WriteCinemaIndex, bool);
  vtkGetMacro(WriteCinemaIndex, bool);

  void SetController(vtkMultiProcessController*);
  vtkGetObjectMacro(Controller, vtkMultiProcessController);

  /// After a write: fragments and bytes of all views (for benchmarks).
  vtkGetMacro(FragmentCount, vtkIdType);
  vtkGetMacro(StoredBytes, vtkIdType);
  vtkGetMacro(RenderSeconds, double);
  /// After a write, this rank's work: fragments it rendered (all views and
  /// time steps, a block's entry fragments included), bytes of fragments it
  /// sent to rank 0 and (rank 0) received.
  vtkGetMacro(RenderedFragments, vtkIdType);
  vtkGetMacro(SentBytes, vtkIdType);
  vtkGetMacro(ReceivedBytes, vtkIdType);
  /// A test's negative control: keep every block-entry fragment in the
  /// merge (the bundle then differs from one rank's). Off by default.
  vtkSetMacro(KeepBlockEntryFragments, bool);
  vtkGetMacro(KeepBlockEntryFragments, bool);
  /// Every rank's counters above, as JSON (on every rank): a list of
  /// objects with rank, fragments_rendered, bytes_sent, bytes_received.
  /// pvpython: w.UpdatePropertyInformation();
  /// json.loads(w.GetProperty("RankCounters").GetData()).
  const char* GetRankCounters() const { return this->RankCounters.c_str(); }

protected:
  vtkContourTreeDepthImageWriter();
  ~vtkContourTreeDepthImageWriter() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  vtkTypeBool ProcessRequest(
    vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*);
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*);
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  void WriteData() override {}

  char* FileName = nullptr;
  int CameraMode = FIT;
  double CameraPosition[3] = { 0, 0, 1 };
  double CameraFocalPoint[3] = { 0, 0, 0 };
  double CameraViewUp[3] = { 0, 1, 0 };
  double CameraViewAngle = 30.0;
  bool CameraParallelProjection = false;
  double CameraParallelScale = 1.0;
  int OrbitCameras = 8;
  int Resolution[2] = { 1920, 1080 };
  // MaximumLayers, SubCellStep, StoreScalars and DeflateLevel take their
  // defaults from the core's RenderOptions / WriteOptions in the
  // constructor (one default per knob).
  int MaximumLayers;
  double SubCellStep;
  bool StoreScalars;
  bool FloatDepth = false;
  int DeflateLevel;
  bool WriteAllTimeSteps = true;
  int TimeStepsPerBundle = 0;
  bool WriteCinemaIndex = true;
  vtkMultiProcessController* Controller = nullptr;
  vtkIdType FragmentCount = 0;
  vtkIdType StoredBytes = 0;
  double RenderSeconds = 0;
  bool KeepBlockEntryFragments = false;
  vtkIdType RenderedFragments = 0;
  vtkIdType SentBytes = 0;
  vtkIdType ReceivedBytes = 0;
  std::string RankCounters = "[]";

private:
  vtkContourTreeDepthImageWriter(const vtkContourTreeDepthImageWriter&) = delete;
  void operator=(const vtkContourTreeDepthImageWriter&) = delete;
  /// Broadcasts whether rank 0 succeeded (error empty there): false on every
  /// rank when it did not.
  bool ShareRootError(std::string& error);
  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
