// A shared library without the registration function.
extern "C" int notAPlugin() { return 7; }
