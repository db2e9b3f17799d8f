//! The `tiedarch` command line: headless analyses for scripts and CI.

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
