//! C3D files (in progress).
