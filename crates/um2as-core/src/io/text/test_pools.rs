//! The thread pools the block-parallel text tests run on.

/// A one-thread pool (everything on the calling thread) and a four-thread one: the two ways
/// [`super::rows`] and [`super::row_writer`] run, which must give the same result.
pub(crate) fn pools() -> &'static [rayon::ThreadPool; 2] {
    static POOLS: std::sync::OnceLock<[rayon::ThreadPool; 2]> = std::sync::OnceLock::new();
    POOLS.get_or_init(|| {
        [1, 4].map(|n| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .expect("a pool")
        })
    })
}
