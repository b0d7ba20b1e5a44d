// The config layer in one include: documents, nodes, ranges, errors, command-line overrides,
// settings tables, enum string tables and the shared text helpers.
#pragma once

#include "armtune/config/document.hpp"
#include "armtune/config/enum_names.hpp"
#include "armtune/config/error.hpp"
#include "armtune/config/fields.hpp"
#include "armtune/config/format.hpp"
#include "armtune/config/node.hpp"
#include "armtune/config/overrides.hpp"
#include "armtune/config/range.hpp"
