// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "Hdf5Lock.h"

#include <hdf5.h>

#include <string>

namespace raysuite::hdf5
{

/// Where HDF5 may be called. While alive, the calling thread holds the
/// process's Hdf5Lock (see there why), and HDF5 does not print its error
/// stack to stderr (probing a file that may be broken is expected to fail):
/// the caller turns failures into exceptions instead, with Describe() for
/// HDF5's own words. The previous print handler (ParaView's, or HDF5's
/// default) comes back afterwards. The lock is taken first: the handler is
/// global in HDF5, and two threads saving and restoring it unlocked could
/// leave HDF5 silenced for good.
class Hdf5Scope
{
public:
  Hdf5Scope()
  {
    if (H5Eget_auto2(H5E_DEFAULT, &this->SavedFunction, &this->SavedData) < 0)
    {
      this->SavedFunction = nullptr;
      this->SavedData = nullptr;
    }
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~Hdf5Scope() { H5Eset_auto2(H5E_DEFAULT, this->SavedFunction, this->SavedData); }
  Hdf5Scope(const Hdf5Scope&) = delete;
  Hdf5Scope& operator=(const Hdf5Scope&) = delete;

  /// The most specific descriptions on the current thread's HDF5 error
  /// stack (from the last failed call), e.g. "truncated file: eof = 800,
  /// ...", or an empty string when the stack is empty.
  static std::string Describe()
  {
    std::string text;
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, &Collect, &text);
    return text;
  }

private:
  static herr_t Collect(unsigned position, const H5E_error2_t* error, void* data)
  {
    auto& text = *static_cast<std::string*>(data);
    // Upward: the innermost (most specific) error first; two are enough.
    if (position < 2 && error && error->desc && *error->desc)
    {
      text += text.empty() ? "" : "; ";
      text += error->desc;
    }
    return 0;
  }

  Hdf5Lock Lock; ///< first member: held before the handler is saved, until it is restored
  H5E_auto2_t SavedFunction = nullptr;
  void* SavedData = nullptr;
};

} // namespace raysuite::hdf5
