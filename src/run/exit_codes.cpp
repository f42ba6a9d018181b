#include "run/exit_codes.hpp"

#include <cstdio>
#include <stdexcept>

#include "io/checkpoint.hpp"
#include "io/lammps_data.hpp"
#include "io/output_file.hpp"
#include "io/run_folder.hpp"
#include "io/scene_error.hpp"
#include "measure/health.hpp"
#include "measure/run_table.hpp"
#include "run/run_checkpoints.hpp"
#include "render_error.hpp"
#include "run_render.hpp"

namespace chute {

int report_failure(std::exception_ptr e) {
  auto say = [](const char* prefix, const char* what, int code) {
    std::fprintf(stderr, "error: %s%s\n", prefix, what);
    return code;
  };
  try {
    std::rethrow_exception(e);
  } catch (const HealthError& x) {
    return say("run stopped by a health check: ", x.what(), 4);
  } catch (const DiskFullError& x) {
    return say("", x.what(), kExitDiskFull);
  } catch (const OutputError& x) {
    return say("", x.what(), 2);
  } catch (const SceneError& x) {
    return say("", x.what(), 2);
  } catch (const RunFolderError& x) {
    return say("", x.what(), 2);
  } catch (const ResumeError& x) {
    return say("", x.what(), 2);
  } catch (const CheckpointError& x) {
    return say("", x.what(), 2);
  } catch (const InputError& x) {
    return say("", x.what(), 2);
  } catch (const LammpsDataError& x) {
    return say("", x.what(), 2);
  } catch (const RunTableError& x) {
    return say("", x.what(), 2);
  } catch (const RenderRequestError& x) {
    return say("", x.what(), 2);
  } catch (const RenderInputError& x) {
    return say("", x.what(), 2);
  } catch (const std::exception& x) {
    return say("", x.what(), 1);
  } catch (...) {
    return say("", "an unknown failure", 1);
  }
}

}  // namespace chute
