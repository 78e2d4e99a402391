// kobuki-studio: entry point; everything lives in ks::app so tests can link it.
#include "cli.h"

int main(int argc, char **argv)
{
    return ks::app::main(argc, argv);
}
