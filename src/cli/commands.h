/* SPDX-License-Identifier: GPL-3.0-or-later
 * Copyright (C) 2026 the aniso authors; see COPYING. */
/* cli/commands.h: one entry point per `aniso <command>`, each in its own
 * file cli/cmd_<command>.c.  argv[0] is the command's name. */
#ifndef ANISO_CLI_COMMANDS_H
#define ANISO_CLI_COMMANDS_H

typedef struct {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
} aniso_cli_command;

int aniso_cmd_samplers(int argc, char **argv);
int aniso_cmd_generate(int argc, char **argv);
/* Commands of the other module groups are declared in their own cmd_*.c and
 * listed in main.c. */

#endif
