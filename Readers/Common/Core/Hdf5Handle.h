// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "Hdf5Lock.h"

#include <hdf5.h>

#include <utility>

namespace raysuite::hdf5
{

/// Owns one HDF5 identifier (file, group, dataset, attribute, dataspace,
/// datatype or property list) and closes it with the matching H5?close when
/// it goes out of scope, so that every path out of a function, exceptions
/// included, leaves no handle (and no file) open. Move-only. Never wrap the
/// library's predefined types (H5T_NATIVE_*, H5T_STD_*): they are not ours
/// to close. Closing takes the Hdf5Lock, so a handle may be destroyed
/// outside the Hdf5Scope that opened it (a reader's file, closed with it).
class Hdf5Handle
{
public:
  Hdf5Handle() noexcept = default;
  /// Takes ownership of id; a negative id (a failed H5?open/create) makes
  /// an empty handle.
  explicit Hdf5Handle(hid_t id) noexcept
    : Id(id < 0 ? H5I_INVALID_HID : id)
  {
  }
  ~Hdf5Handle() { this->Reset(); }

  Hdf5Handle(const Hdf5Handle&) = delete;
  Hdf5Handle& operator=(const Hdf5Handle&) = delete;
  Hdf5Handle(Hdf5Handle&& other) noexcept
    : Id(other.Release())
  {
  }
  Hdf5Handle& operator=(Hdf5Handle&& other) noexcept
  {
    if (this != &other)
    {
      this->Reset(other.Release());
    }
    return *this;
  }

  hid_t Get() const noexcept { return this->Id; }
  bool Valid() const noexcept { return this->Id >= 0; }
  explicit operator bool() const noexcept { return this->Valid(); }

  /// Gives the id up without closing it.
  hid_t Release() noexcept { return std::exchange(this->Id, H5I_INVALID_HID); }

  /// Closes the held id (if any) and takes id instead.
  void Reset(hid_t id = H5I_INVALID_HID) noexcept
  {
    if (this->Id >= 0)
    {
      const Hdf5Lock lock;
      Close(this->Id);
    }
    this->Id = id < 0 ? H5I_INVALID_HID : id;
  }

private:
  static void Close(hid_t id) noexcept
  {
    switch (H5Iget_type(id))
    {
      case H5I_FILE:
        H5Fclose(id);
        break;
      case H5I_GROUP:
        H5Gclose(id);
        break;
      case H5I_DATASET:
        H5Dclose(id);
        break;
      case H5I_ATTR:
        H5Aclose(id);
        break;
      case H5I_DATASPACE:
        H5Sclose(id);
        break;
      case H5I_DATATYPE:
        H5Tclose(id);
        break;
      case H5I_GENPROP_LST:
        H5Pclose(id);
        break;
      default:
        H5Idec_ref(id);
        break;
    }
  }

  hid_t Id = H5I_INVALID_HID;
};

} // namespace raysuite::hdf5
