// SPDX-License-Identifier: BSD-3-Clause
// The setter and getter of a filter's knob that lives in a core struct the
// filter keeps behind a pointer (one default per knob: the struct's).
#pragma once

#include <algorithm>

/// Class::SetName(value) clamps value to [Lo, Hi] as the XML's range does,
/// writes it into this->Owner->Name and calls Modified() when it changed;
/// Class::GetName() reads it back.
#define RAYSUITE_STRUCT_KNOB(Class, Owner, Name, Type, Lo, Hi)                                     \
  void Class::Set##Name(Type value)                                                                \
  {                                                                                                \
    const auto clamped = decltype(this->Owner->Name)(std::clamp<Type>(value, Lo, Hi));             \
    if (this->Owner->Name != clamped)                                                              \
    {                                                                                              \
      this->Owner->Name = clamped;                                                                 \
      this->Modified();                                                                            \
    }                                                                                              \
  }                                                                                                \
  Type Class::Get##Name() const                                                                    \
  {                                                                                                \
    return Type(this->Owner->Name);                                                                \
  }
