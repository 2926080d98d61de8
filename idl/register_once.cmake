# Post-processes one fastddsgen 2.3 <name>TypeObject.cxx: its register<name>Types() is called from the constructor
# of every generated struct, so every sample constructed (each write, each take) re-ran a dozen TypeObjectFactory
# lookups and insertions under the factory's mutex -- ~9 % of the CPU of a lock-step bench (perf), in every
# process. Upstream: eProsima/Fast-DDS-Gen#184 (fixed in later generators with the same std::call_once).
# Usage: cmake -DFILE=<path>/<name>TypeObject.cxx -DNAME=<name> -P register_once.cmake
file(READ ${FILE} text)
set(fn "void register${NAME}Types()")
string(FIND "${text}" "${fn}\n{" at)
if(at EQUAL -1)
  message(FATAL_ERROR "register_once.cmake: '${fn}' not found in ${FILE} (fastddsgen output changed?)")
endif()
string(REPLACE "${fn}\n{" "static void register${NAME}TypesOnce()\n{" text "${text}")
string(APPEND text
       "\n// rotamag (idl/register_once.cmake): once per process, not once per constructed sample.\n"
       "${fn}\n{\n    static std::once_flag once;\n    std::call_once(once, register${NAME}TypesOnce);\n}\n")
file(WRITE ${FILE} "#include <mutex>\n${text}")
