#pragma once
// The commands of the CLI, one function each: argc and argv as main() got them (argv[1] the
// command's name), the exit code returned. main.cpp's table dispatches to them and documents them.
namespace sdfc::cli {

int cmd_compile(int argc, char** argv);   // compile_command.cpp
int cmd_eval(int argc, char** argv);      // inspect_commands.cpp
int cmd_catalogue(int argc, char** argv);
int cmd_schema(int argc, char** argv);
int cmd_check(int argc, char** argv);     // check_commands.cpp
int cmd_fuzz(int argc, char** argv);
int cmd_render(int argc, char** argv);    // run_commands.cpp
int cmd_simulate(int argc, char** argv);
int cmd_view(int argc, char** argv);
int cmd_bench(int argc, char** argv);

}  // namespace sdfc::cli
