//! `tmdopt`: parse, validate, run (see [`tmdopt::cli`]).

fn main() {
    std::process::exit(tmdopt::cli::main());
}
