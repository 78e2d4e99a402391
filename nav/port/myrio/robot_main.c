/* robot_main.c - main() of kobuki-robot: the runtime around the linked KobukiNavigationStatechart. */
#include "kobukiNavigationStatechart.h"
#include "robot_runtime.h"

int main(int argc, char **argv)
{
    return ks_robot_main(argc, argv, KobukiNavigationStatechart);
}
