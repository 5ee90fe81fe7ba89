// Empty: the translation unit that builds generator/precompiled.hpp's precompiled header for
// stvkc_precompiled, which every stage after common reuses (generator/CMakeLists.txt).
