#pragma once
// The studies' side-by-side runs (validate's truth beside its RK4, the diagnosis's variants): each
// on a thread of its own, or, in a build without threads (the web page's WebAssembly), in turn
// when its result is asked for. The runs are pure, so the results are the same either way.
#include <future>
#include <utility>

namespace marsatt::studies::detail {

#if defined(__EMSCRIPTEN__) && !defined(__EMSCRIPTEN_PTHREADS__)
inline constexpr std::launch kSideBySide = std::launch::deferred;
#else
inline constexpr std::launch kSideBySide = std::launch::async;
#endif

template <class F>
auto side_by_side(F&& f) {
  return std::async(kSideBySide, std::forward<F>(f));
}

}  // namespace marsatt::studies::detail
