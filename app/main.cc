#include "app/commands.h"

int main(int argc, char** argv) { return stereoped::app::Main(argc, argv); }
