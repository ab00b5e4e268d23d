#pragma once
// The ARKODE table of each ErkMethod (private: erk.cpp and arkode.cpp).
#include <arkode/arkode_butcher_erk.h>

#include "marsatt/integrators/erk.hpp"

namespace marsatt {

inline ARKODE_ERKTableID arkode_table_id(ErkMethod m) {
  switch (m) {
    case ErkMethod::dopri5: return ARKODE_DORMAND_PRINCE_7_4_5;
    case ErkMethod::verner6: return ARKODE_VERNER_8_5_6;
    case ErkMethod::fehlberg8: return ARKODE_FEHLBERG_13_7_8;
  }
  return ARKODE_DORMAND_PRINCE_7_4_5;
}

}  // namespace marsatt
