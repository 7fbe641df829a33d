//! The `quadsim` command-line tool.
fn main() -> std::process::ExitCode {
    quadsim_cli::main()
}
