/* lfd_export.h -- symbol export macro for lfd's public headers. */
#ifndef LFD_LFD_EXPORT_H_
#define LFD_LFD_EXPORT_H_

#if defined(_WIN32)
#if defined(LFD_BUILDING_LIBRARY)
#define LFD_API __declspec(dllexport)
#else
#define LFD_API __declspec(dllimport)
#endif
#elif defined(__GNUC__) || defined(__clang__)
#define LFD_API __attribute__((visibility("default")))
#else
#define LFD_API
#endif

#endif /* LFD_LFD_EXPORT_H_ */
