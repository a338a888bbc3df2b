//! trc (in progress).
