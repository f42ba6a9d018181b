#include "app/exit_codes.hpp"

#include <cstdio>
#include <stdexcept>

#include "app/run_checkpoints.hpp"
#include "io/checkpoint.hpp"
#include "io/run_folder.hpp"
#include "io/scene_error.hpp"
#include "measure/health.hpp"

namespace chute {

int report_failure(std::exception_ptr e) {
  try {
    std::rethrow_exception(e);
  } catch (const HealthError& x) {
    std::fprintf(stderr, "error: run stopped by a health check: %s\n", x.what());
    return 4;
  } catch (const SceneError& x) {
    std::fprintf(stderr, "error: %s\n", x.what());
    return 2;
  } catch (const RunFolderError& x) {
    std::fprintf(stderr, "error: %s\n", x.what());
    return 2;
  } catch (const ResumeError& x) {
    std::fprintf(stderr, "error: %s\n", x.what());
    return 2;
  } catch (const CheckpointError& x) {
    std::fprintf(stderr, "error: %s\n", x.what());
    return 2;
  } catch (const std::exception& x) {
    std::fprintf(stderr, "error: %s\n", x.what());
    return 1;
  } catch (...) {
    std::fprintf(stderr, "error: an unknown failure\n");
    return 1;
  }
}

}  // namespace chute
