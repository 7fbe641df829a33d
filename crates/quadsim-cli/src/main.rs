//! The `quadsim` command-line tool.

/// Counts allocations for `quadsim bench`'s per-step figures.
#[global_allocator]
static GLOBAL: quadsim_cli::CountingAllocator = quadsim_cli::CountingAllocator;

fn main() -> std::process::ExitCode {
    quadsim_cli::main()
}
