// Linked against every marmot:: target the installed package exports: the build fails if
// marmotConfig.cmake does not find a package one of them needs.
int main() { return 0; }
