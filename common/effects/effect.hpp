// The Effect interface lives in core/effect.hpp, below dem/ and pfv/, so that no
// physics file includes the run loop's folder. This header only forwards for
// dem/contact_effect.hpp, which the contact-engine work owns; include
// core/effect.hpp instead, and remove this file once nothing includes it.
#pragma once

#include "core/effect.hpp"
