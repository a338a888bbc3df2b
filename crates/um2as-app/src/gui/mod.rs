//! The app (in progress).
