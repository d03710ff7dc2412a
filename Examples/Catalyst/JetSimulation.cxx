// SPDX-License-Identifier: BSD-3-Clause
// A small MPI simulation instrumented with ParaView Catalyst (the legacy
// vtkCPProcessor API of ParaView 5.11): three pulsing scalar jets advected by a
// swirling flow through the unit cube, first-order upwind on an n^3 grid,
// split in z slabs over the ranks (one ghost plane each side, exchanged
// every sub-step). It writes no file itself: every output step it hands its
// slab as a vtkImageData piece (extent of its points plus the neighbour's
// first plane, whole extent the grid's) to the Catalyst scripts given.
//
// Usage: [mpiexec -n N] raysuite-jet-simulation [--steps 20] [--size 40]
//        [--substeps 8] [--timing timing.json] script.py [script.py ...]
// Scripts are Catalyst v2 Python scripts (catalyst_execute) or legacy
// coprocessing scripts (DoCoProcessing), detected by vtkCPPythonPipeline.
#include "vtkCPDataDescription.h"
#include "vtkCPInputDataDescription.h"
#include "vtkCPProcessor.h"
#include "vtkCPPythonPipeline.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"

#include <mpi.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace
{
struct Options
{
  int Steps = 20, Size = 40, Substeps = 8;
  std::string Timing;
  std::vector<std::string> Scripts;
};

bool Parse(int argc, char** argv, Options& o)
{
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    auto next = [&]() -> const char* { return i + 1 < argc ? argv[++i] : nullptr; };
    const char* v = nullptr;
    if (a == "--steps" && (v = next()))
      o.Steps = std::atoi(v);
    else if (a == "--size" && (v = next()))
      o.Size = std::atoi(v);
    else if (a == "--substeps" && (v = next()))
      o.Substeps = std::atoi(v);
    else if (a == "--timing" && (v = next()))
      o.Timing = v;
    else if (!a.empty() && a[0] != '-')
      o.Scripts.push_back(a);
    else
      return false;
  }
  return o.Steps > 0 && o.Size >= 8 && o.Substeps > 0;
}

/// The rank's slab: points [Z0, Z1] of the grid's z, stored with one ghost
/// plane below and above (index 0 and Planes() + 1).
struct Slab
{
  int N, Z0, Z1, Rank, Ranks;
  double H;
  std::vector<double> C, Next; ///< the scalar, (Planes() + 2) * N * N
  int Planes() const { return Z1 - Z0 + 1; }
  std::size_t At(int i, int j, int kLocal) const
  {
    return std::size_t(i) +
      std::size_t(N) * (std::size_t(j) + std::size_t(N) * std::size_t(kLocal));
  }
};

/// The flow: a jet along +z (strongest on the axis x = y = 0.5) in a swirl
/// about that axis.
void Velocity(double x, double y, double /*z*/, double v[3])
{
  const double dx = x - 0.5, dy = y - 0.5, r2 = dx * dx + dy * dy;
  v[0] = -1.5 * dy;
  v[1] = 1.5 * dx;
  v[2] = 0.15 + 0.85 * std::exp(-r2 / 0.02);
}

/// The inflow at z = 0: three jets around the axis, each pulsing in time
/// with its own phase (separate maxima: the contour tree has branches).
double Inflow(double x, double y, double t)
{
  double c = 0;
  for (int jet = 0; jet < 3; ++jet)
  {
    const double angle = 2.0944 * jet;
    const double dx = x - 0.5 - 0.2 * std::cos(angle), dy = y - 0.5 - 0.2 * std::sin(angle);
    c += std::exp(-(dx * dx + dy * dy) / 0.006) * (0.55 + 0.45 * std::sin(20.0 * t + angle));
  }
  return c;
}

void ExchangeGhosts(Slab& s)
{
  const int plane = s.N * s.N, below = s.Rank - 1, above = s.Rank + 1;
  double* c = s.C.data();
  // Up: my top plane to the rank above, its ghost below; and down.
  MPI_Sendrecv(c + s.At(0, 0, s.Planes()), plane, MPI_DOUBLE,
    above < s.Ranks ? above : MPI_PROC_NULL, 0, c, plane, MPI_DOUBLE,
    below >= 0 ? below : MPI_PROC_NULL, 0, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  MPI_Sendrecv(c + s.At(0, 0, 1), plane, MPI_DOUBLE, below >= 0 ? below : MPI_PROC_NULL, 1,
    c + s.At(0, 0, s.Planes() + 1), plane, MPI_DOUBLE, above < s.Ranks ? above : MPI_PROC_NULL, 1,
    MPI_COMM_WORLD, MPI_STATUS_IGNORE);
}

/// One explicit upwind step of dc/dt + v . grad c = 0 (inflow at z = 0,
/// zero-gradient elsewhere at the boundary).
void Advance(Slab& s, double t, double dt)
{
  ExchangeGhosts(s);
  const int n = s.N;
  for (int k = 1; k <= s.Planes(); ++k)
  {
    const int kg = s.Z0 + k - 1;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
      {
        const double x = i * s.H, y = j * s.H, z = kg * s.H;
        if (kg == 0)
        {
          s.Next[s.At(i, j, k)] = Inflow(x, y, t + dt);
          continue;
        }
        double v[3];
        Velocity(x, y, z, v);
        const double c = s.C[s.At(i, j, k)];
        auto value = [&](int ii, int jj, int kk)
        {
          ii = std::clamp(ii, 0, n - 1);
          jj = std::clamp(jj, 0, n - 1);
          if (s.Z0 + kk - 1 > n - 1)
            kk = k; // zero gradient at the outflow
          return s.C[s.At(ii, jj, kk)];
        };
        const double ddx = v[0] > 0 ? c - value(i - 1, j, k) : value(i + 1, j, k) - c;
        const double ddy = v[1] > 0 ? c - value(i, j - 1, k) : value(i, j + 1, k) - c;
        const double ddz = c - value(i, j, k - 1); // v[2] > 0 everywhere
        s.Next[s.At(i, j, k)] = c - dt / s.H * (v[0] * ddx + v[1] * ddy + v[2] * ddz);
      }
  }
  std::swap(s.C, s.Next);
}

/// The slab as Catalyst's piece: its points and the rank above's first
/// plane (so that the pieces cover every cell), whole extent the grid's.
vtkImageData* MakePiece(Slab& s)
{
  ExchangeGhosts(s);
  const int top = std::min(s.Z1 + 1, s.N - 1);
  vtkImageData* image = vtkImageData::New();
  image->SetExtent(0, s.N - 1, 0, s.N - 1, s.Z0, top);
  image->SetSpacing(s.H, s.H, s.H);
  image->SetOrigin(0, 0, 0);
  const vtkIdType count = vtkIdType(s.N) * s.N * (top - s.Z0 + 1);
  vtkNew<vtkFloatArray> scalar;
  scalar->SetName("jet");
  scalar->SetNumberOfTuples(count);
  vtkNew<vtkFloatArray> velocity;
  velocity->SetName("velocity");
  velocity->SetNumberOfComponents(3);
  velocity->SetNumberOfTuples(count);
  vtkIdType at = 0;
  for (int kg = s.Z0; kg <= top; ++kg)
    for (int j = 0; j < s.N; ++j)
      for (int i = 0; i < s.N; ++i, ++at)
      {
        scalar->SetValue(at, float(s.C[s.At(i, j, kg - s.Z0 + 1)]));
        double v[3];
        Velocity(i * s.H, j * s.H, kg * s.H, v);
        velocity->SetTypedTuple(
          at, std::array<float, 3>{ float(v[0]), float(v[1]), float(v[2]) }.data());
      }
  image->GetPointData()->SetScalars(scalar);
  image->GetPointData()->AddArray(velocity);
  return image;
}

double Now()
{
  return MPI_Wtime();
}

/// This process's rank and the number of ranks.
std::pair<int, int> RankAndSize()
{
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return { rank, size };
}

double MaxOverRanks(double v)
{
  double m = v;
  MPI_Allreduce(&v, &m, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
  return m;
}
} // namespace

int main(int argc, char** argv)
{
  MPI_Init(&argc, &argv);
  Options o;
  const auto [rank, ranks] = RankAndSize();
  if (!Parse(argc, argv, o) || o.Size < 2 * ranks)
  {
    if (rank == 0)
      std::fprintf(stderr,
        "usage: raysuite-jet-simulation [--steps N] [--size n] [--substeps s] [--timing file.json] "
        "script.py ...\n");
    MPI_Finalize();
    return 2;
  }

  Slab s;
  s.N = o.Size;
  s.Rank = rank;
  s.Ranks = ranks;
  s.H = 1.0 / (o.Size - 1);
  s.Z0 = rank * o.Size / ranks;
  s.Z1 = (rank + 1) * o.Size / ranks - 1;
  s.C.assign(std::size_t(s.Planes() + 2) * s.N * s.N, 0.0);
  s.Next = s.C;

  // Catalyst: one processor, a pipeline per script (MPI is initialised
  // already, so vtkCPProcessor uses MPI_COMM_WORLD); freed before
  // MPI_Finalize.
  vtkSmartPointer<vtkCPProcessor> processor = vtkSmartPointer<vtkCPProcessor>::New();
  processor->Initialize();
  for (const std::string& script : o.Scripts)
  {
    // Version 2 (catalyst_execute) unless the script says otherwise.
    vtkSmartPointer<vtkCPPythonPipeline> pipeline =
      vtkCPPythonPipeline::CreateAndInitializePipeline(script.c_str(), 2);
    if (!pipeline)
    {
      if (rank == 0)
        std::fprintf(stderr, "jet simulation: cannot load Catalyst script %s\n", script.c_str());
      processor->Finalize();
      processor = nullptr;
      MPI_Finalize();
      return 1;
    }
    processor->AddPipeline(pipeline);
  }

  // dt from the CFL condition of the fastest velocity (about 1.3).
  const double dt = 0.3 * s.H / 1.3;
  double t = 0;
  std::vector<double> times, simSeconds, catalystSeconds;
  for (int step = 0; step < o.Steps; ++step)
  {
    const double t0 = Now();
    for (int sub = 0; sub < o.Substeps; ++sub, t += dt)
      Advance(s, t, dt);
    const double t1 = Now();
    vtkNew<vtkCPDataDescription> description;
    description->AddInput("input");
    description->SetTimeData(t, step);
    if (processor->RequestDataDescription(description) != 0)
    {
      vtkCPInputDataDescription* input = description->GetInputDescriptionByName("input");
      vtkImageData* piece = MakePiece(s);
      input->SetWholeExtent(0, s.N - 1, 0, s.N - 1, 0, s.N - 1);
      input->SetGrid(piece);
      processor->CoProcess(description);
      piece->Delete();
    }
    const double t2 = Now();
    times.push_back(t);
    simSeconds.push_back(MaxOverRanks(t1 - t0));
    catalystSeconds.push_back(MaxOverRanks(t2 - t1));
    if (rank == 0)
      std::printf("jet simulation: step %d time %.6f simulation %.4f s catalyst %.4f s\n", step, t,
        simSeconds.back(), catalystSeconds.back());
    std::fflush(stdout);
  }
  processor->Finalize();
  processor = nullptr;

  if (rank == 0 && !o.Timing.empty())
  {
    std::ofstream out(o.Timing);
    out.precision(17);
    out << "{\"ranks\": " << ranks << ", \"size\": " << o.Size << ", \"substeps\": " << o.Substeps;
    const std::pair<const char*, const std::vector<double>*> lists[] = { { "times", &times },
      { "simulation_seconds", &simSeconds }, { "catalyst_seconds", &catalystSeconds } };
    for (const auto& list : lists)
    {
      out << ", \"" << list.first << "\": [";
      for (std::size_t i = 0; i < list.second->size(); ++i)
        out << (i ? ", " : "") << (*list.second)[i];
      out << "]";
    }
    out << "}\n";
  }
  MPI_Finalize();
  return 0;
}
