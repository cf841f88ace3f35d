// apps/memory_budget.h — memory sizes on the command line (--max-memory) and the default budget.
#pragma once

#include <cstdint>
#include <string>

namespace mocap::apps {

// "2G", "1.5GB", "500M", "800MiB", "64k", "123456" (bytes; K, M, G, T are powers of 1024, with or without B
// or iB). Throws UsageError naming the option otherwise, or for a size below 1 MiB.
std::int64_t ParseMemorySize(const std::string& text, const std::string& option);
// Half the machine's physical memory (sysconf), or 4 GiB when it cannot be read.
std::int64_t DefaultMemoryBudget();
// "1.3 GiB", "512 MiB", "20 KiB", "12 B".
std::string FormatBytes(std::int64_t bytes);

}  // namespace mocap::apps
