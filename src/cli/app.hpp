#pragma once
namespace shz::cli {
// Parses the command line and runs the chosen command. Returns the exit code:
// 0 ok, 1 runtime failure, 2 bad input (config, options).
int main(int argc, char** argv);
}
