//! csv_markers (in progress).
