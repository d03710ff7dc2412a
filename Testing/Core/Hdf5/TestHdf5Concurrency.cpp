// SPDX-License-Identifier: BSD-3-Clause
// The process's one HDF5 lock (Readers/Common/Core/Hdf5Lock.h): threads
// using the shared HDF5 helpers at once take turns, each gets back exactly
// what it wrote, HDF5's print handler survives, and handles may be closed
// on any thread. A control without the lock shows that the threads of
// these tests do run inside the measured section at the same time, so
// "never two at once" is the lock's doing.
#include "Hdf5Io.h"
#include "Hdf5Lock.h"
#include "Hdf5Scope.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace
{
namespace h5 = raysuite::hdf5;

constexpr int Threads = 8;
constexpr int Rounds = 6;
constexpr hsize_t Side = 64; // a Side x Side dataset per file

/// How many threads are inside a section now, and the most seen at once.
struct Occupancy
{
  std::atomic<int> Inside{ 0 };
  std::atomic<int> Most{ 0 };

  void Enter()
  {
    const int now = ++this->Inside;
    int most = this->Most.load();
    while (now > most && !this->Most.compare_exchange_weak(most, now))
    {
    }
  }
  void Leave() { --this->Inside; }
};

/// Runs work(thread) on Threads threads started together.
void RunTogether(const std::function<void(int)>& work)
{
  std::atomic<bool> go{ false };
  std::vector<std::thread> threads;
  for (int t = 0; t < Threads; ++t)
  {
    threads.emplace_back(
      [&, t]
      {
        while (!go.load())
        {
          std::this_thread::yield();
        }
        work(t);
      });
  }
  go = true;
  for (std::thread& thread : threads)
  {
    thread.join();
  }
}

std::vector<double> ValuesOf(int thread, int round)
{
  std::vector<double> values(Side * Side);
  for (std::size_t i = 0; i < values.size(); ++i)
  {
    values[i] = 1e6 * thread + 1e3 * round + double(i) / 7.0;
  }
  return values;
}

/// HDF5 objects open anywhere in the library (0 when every handle closed).
ssize_t OpenObjects()
{
  const h5::Hdf5Scope scope;
  return H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL);
}

class Hdf5Concurrency : public ::testing::Test
{
protected:
  void SetUp() override
  {
    this->Directory =
      std::filesystem::temp_directory_path() / ("raysuite-hdf5-" + std::to_string(::getpid()));
    std::filesystem::create_directories(this->Directory);
  }
  void TearDown() override
  {
    std::error_code ignored;
    std::filesystem::remove_all(this->Directory, ignored);
  }

  std::string FileOf(int thread, int round) const
  {
    return (this->Directory / ("t" + std::to_string(thread) + "r" + std::to_string(round) + ".h5"))
      .string();
  }

  /// Writes a file through the helpers (values, an integer and a string
  /// attribute), counting the thread inside the scope.
  void Write(int thread, int round, Occupancy& occupancy) const
  {
    const std::vector<double> values = ValuesOf(thread, round);
    const std::string path = this->FileOf(thread, round);
    const h5::Hdf5Scope scope;
    occupancy.Enter();
    const h5::Hdf5Handle access = h5::CreateFileAccess(true);
    const h5::Hdf5Handle file(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.Get()));
    if (!file)
    {
      h5::Fail("cannot create " + path);
    }
    h5::WriteDataset(file.Get(), "values", path + ":/values", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE,
      values.data(), { Side, Side }, round % 2); // deflate on every other round
    const std::int64_t id = thread;
    h5::WriteAttribute(file.Get(), "thread", path, H5T_STD_I64LE, H5T_NATIVE_INT64, &id);
    h5::WriteStringAttribute(file.Get(), "name", path, "thread " + std::to_string(thread));
    occupancy.Leave();
  }

  /// Reads a file of Write back; throws unless it holds what was written.
  void ReadBack(int thread, int round, Occupancy& occupancy) const
  {
    const std::string path = this->FileOf(thread, round);
    const h5::Hdf5Scope scope;
    occupancy.Enter();
    const h5::Hdf5Handle access = h5::CreateFileAccess(false);
    const h5::Hdf5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, access.Get()));
    if (!file)
    {
      h5::Fail("cannot open " + path);
    }
    const h5::Hdf5Handle dataset = h5::OpenDataset(file.Get(), "values", path + ":/values");
    const h5::DatasetShape shape = h5::DescribeDataset(dataset.Get(), path + ":/values");
    const std::vector<double> values =
      h5::ReadVector<double>(dataset.Get(), shape, H5T_NATIVE_DOUBLE, path + ":/values");
    const bool same = shape.Dims == std::vector<hsize_t>{ Side, Side } &&
      values == ValuesOf(thread, round) &&
      h5::ReadIntegerAttribute(file.Get(), "thread", path) == thread &&
      h5::ReadStringAttribute(file.Get(), "name", path) == "thread " + std::to_string(thread);
    occupancy.Leave();
    if (!same)
    {
      throw std::runtime_error(
        path + " does not hold what thread " + std::to_string(thread) + " wrote");
    }
  }

  std::filesystem::path Directory;
};

TEST_F(Hdf5Concurrency, ThreadsTakeTurnsAndEachReadsBackWhatItWrote)
{
  Occupancy occupancy;
  for (int thread = 0; thread < Threads; ++thread)
  {
    this->Write(thread, 0, occupancy); // round 0: read by a neighbour below
  }
  std::vector<std::string> messages(Threads);
  RunTogether(
    [&](int thread)
    {
      try
      {
        for (int round = 1; round < Rounds; ++round)
        {
          this->Write(thread, round, occupancy);
          this->ReadBack(thread, round, occupancy);
          this->ReadBack((thread + 1) % Threads, 0, occupancy);
        }
      }
      catch (const std::exception& error)
      {
        messages[thread] = error.what();
      }
    });
  for (const std::string& message : messages)
  {
    EXPECT_TRUE(message.empty()) << message;
  }
  for (int thread = 0; thread < Threads; ++thread)
  {
    EXPECT_NO_THROW(this->ReadBack(thread, Rounds - 1, occupancy));
  }
  EXPECT_EQ(occupancy.Most.load(), 1) << "two threads were inside an Hdf5Scope at once";
  EXPECT_EQ(OpenObjects(), 0);
  EXPECT_FALSE(h5::Hdf5Lock::HeldByThisThread());
}

TEST_F(Hdf5Concurrency, WithoutTheLockTheSameThreadsOverlap)
{
  // The negative control of the test above: the same threads and the same
  // counting, a section of about the same length, no Hdf5Scope.
  Occupancy occupancy;
  RunTogether(
    [&](int)
    {
      for (int round = 0; round < 3 * Rounds; ++round)
      {
        occupancy.Enter();
        std::this_thread::sleep_for(std::chrono::microseconds(500));
        occupancy.Leave();
      }
    });
  EXPECT_GT(occupancy.Most.load(), 1);
}

int CountingHandler(hid_t, void* data)
{
  ++*static_cast<std::atomic<int>*>(data);
  return 0;
}

TEST_F(Hdf5Concurrency, ScopesOnManyThreadsLeaveThePrintHandlerAsTheyFoundIt)
{
  std::atomic<int> printed{ 0 };
  H5E_auto2_t savedFunction = nullptr;
  void* savedData = nullptr;
  H5Eget_auto2(H5E_DEFAULT, &savedFunction, &savedData);
  H5Eset_auto2(H5E_DEFAULT, &CountingHandler, &printed);
  std::atomic<int> described{ 0 };
  RunTogether(
    [&](int thread)
    {
      for (int round = 0; round < Rounds; ++round)
      {
        const h5::Hdf5Scope scope;
        const std::string path = this->FileOf(thread, round) + ".missing";
        const h5::Hdf5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
        try
        {
          h5::Fail("cannot open " + path);
        }
        catch (const std::runtime_error& error)
        {
          // HDF5's own words of this thread's failure, not of another's.
          const std::string text = error.what();
          described += text.find("(HDF5: ") != std::string::npos && !file;
        }
      }
    });
  H5E_auto2_t function = nullptr;
  void* data = nullptr;
  H5Eget_auto2(H5E_DEFAULT, &function, &data);
  EXPECT_EQ(function, &CountingHandler);
  EXPECT_EQ(data, &printed);
  EXPECT_EQ(printed.load(), 0) << "HDF5 printed inside an Hdf5Scope";
  EXPECT_EQ(described.load(), Threads * Rounds);
  // Control: outside a scope the same failure does reach the handler.
  {
    const h5::Hdf5Lock lock; // not quiet, still one thread at a time
    const h5::Hdf5Handle file(
      H5Fopen((this->FileOf(0, 0) + ".missing").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    EXPECT_FALSE(file);
    H5Eclear2(H5E_DEFAULT);
  }
  EXPECT_GT(printed.load(), 0);
  H5Eset_auto2(H5E_DEFAULT, savedFunction, savedData);
}

TEST_F(Hdf5Concurrency, HandlesMayCloseOnAnyThreadOutsideTheirScope)
{
  Occupancy unused;
  for (int thread = 0; thread < Threads; ++thread)
  {
    this->Write(thread, 0, unused);
  }
  std::vector<h5::Hdf5Handle> files(Threads);
  {
    const h5::Hdf5Scope scope;
    for (int thread = 0; thread < Threads; ++thread)
    {
      files[thread].Reset(H5Fopen(this->FileOf(thread, 0).c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
      ASSERT_TRUE(files[thread]);
    }
  }
  EXPECT_EQ(OpenObjects(), Threads);
  // Each thread closes one of them with no scope of its own while the
  // others write and read: Hdf5Handle takes the lock itself.
  RunTogether(
    [&](int thread)
    {
      EXPECT_FALSE(h5::Hdf5Lock::HeldByThisThread());
      files[thread].Reset();
      Occupancy occupancy;
      this->Write(thread, 1, occupancy);
      this->ReadBack(thread, 1, occupancy);
    });
  EXPECT_EQ(OpenObjects(), 0);
}

TEST(Hdf5Lock, ScopesNestOnOneThread)
{
  EXPECT_FALSE(raysuite::hdf5::Hdf5Lock::HeldByThisThread());
  {
    const raysuite::hdf5::Hdf5Scope outer;
    {
      const raysuite::hdf5::Hdf5Scope inner; // a public function calling another
      EXPECT_TRUE(raysuite::hdf5::Hdf5Lock::HeldByThisThread());
    }
    EXPECT_TRUE(raysuite::hdf5::Hdf5Lock::HeldByThisThread());
  }
  EXPECT_FALSE(raysuite::hdf5::Hdf5Lock::HeldByThisThread());
}

} // namespace
