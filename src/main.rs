fn main() {
    std::process::exit(postgrasp::cli::main());
}
