fn main() {
    eprintln!("fmu-build: not yet implemented (issue 3)");
    std::process::exit(1);
}
