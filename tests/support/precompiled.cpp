// The translation unit that builds the tests' precompiled header (support/precompiled.hpp).
