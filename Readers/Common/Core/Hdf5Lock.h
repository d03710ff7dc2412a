// SPDX-License-Identifier: BSD-3-Clause
#pragma once

namespace raysuite::hdf5
{

/// The one lock around every HDF5 call RaySuite makes (the LDI bundle
/// format, Task Volume's brick files, and whatever comes next).
///
/// Why: the HDF5 in the process is the one ParaView links (Debian:
/// libhdf5-openmpi, 1.10), built without --enable-threadsafe, so nothing in
/// the library guards its global state (the identifier tables, the metadata
/// cache, the error stack and its print handler). RaySuite calls it from
/// more than one thread: Task Volume reads bricks from TBB tasks while it
/// renders, and a pipeline may write or read a bundle meanwhile. Two calls
/// at once corrupt that state. So every call runs while its thread holds
/// this lock, and there is one lock per process: it lives in the shared
/// library RaySuiteHdf5 (a static copy in each plugin would make one lock
/// per plugin).
///
/// How: open an Hdf5Scope (which holds an Hdf5Lock) around any sequence of
/// HDF5 calls; Hdf5Handle takes the lock itself to close its identifier,
/// so handles may outlive the scope that opened them. The lock is
/// recursive: scopes nest (a public function of the format calling
/// another one). Holding it while calling back into code that waits for
/// another thread's HDF5 work would deadlock: keep callbacks out of scopes.
class Hdf5Lock
{
public:
  Hdf5Lock();
  ~Hdf5Lock();
  Hdf5Lock(const Hdf5Lock&) = delete;
  Hdf5Lock& operator=(const Hdf5Lock&) = delete;

  /// Whether the calling thread holds the lock (tests, assertions).
  static bool HeldByThisThread() noexcept;
};

} // namespace raysuite::hdf5
