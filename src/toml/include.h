#pragma once
// toml++ with its -Wshadow warnings silenced (they show when its headers are not system headers).

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#include <toml++/toml.h>
#pragma GCC diagnostic pop
