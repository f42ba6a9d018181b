#include "grain_dataset.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkTypeInt32Array.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnsignedCharArray.h>

namespace chute {

namespace {

template <class A>
vtkSmartPointer<A> named(const char* name, int components, vtkIdType tuples) {
  auto a = vtkSmartPointer<A>::New();
  a->SetName(name);
  a->SetNumberOfComponents(components);
  a->SetNumberOfTuples(tuples);
  return a;
}

void add_scalar(vtkFieldData* f, const char* name, double v) {
  auto a = named<vtkDoubleArray>(name, 1, 1);
  a->SetValue(0, v);
  f->AddArray(a);
}

void add_meta(vtkDataObject* d, const FrameMeta& m) {
  vtkFieldData* f = d->GetFieldData();
  add_scalar(f, "TimeValue", m.time);
  add_scalar(f, "step", double(m.step));
  add_scalar(f, "theta_deg", m.theta_deg);
  add_scalar(f, "mu", m.mu);
  add_scalar(f, "k_n", m.k_n);
  add_scalar(f, "H", m.h_nominal);
  add_scalar(f, "lx", m.lx);
  add_scalar(f, "ly", m.ly);
  add_scalar(f, "z_base", m.z_base);
}

double field(vtkFieldData* f, const char* name) {
  vtkDataArray* a = f ? f->GetArray(name) : nullptr;
  return a && a->GetNumberOfTuples() > 0 ? a->GetTuple1(0) : 0.0;
}

}  // namespace

ContactCounts count_contacts(std::size_t n, const std::vector<ContactRecord>& contacts) {
  ContactCounts c;
  c.coordination.assign(n, 0);
  c.sliding.assign(n, 0);
  for (const auto& k : contacts) {
    for (const std::int32_t g : {k.i, k.j}) {
      ++c.coordination[g];
      c.sliding[g] += k.sliding ? 1 : 0;
    }
  }
  return c;
}

FrameMeta frame_meta(const Snapshot& s, double h_nominal) {
  FrameMeta m;
  m.time = s.time;
  m.step = s.step;
  m.theta_deg = s.theta_deg;
  m.mu = s.model.mu;
  m.k_n = s.model.k_n;
  m.h_nominal = h_nominal;
  m.lx = s.box.lx;
  m.ly = s.box.ly;
  m.z_base = s.z_base;
  return m;
}

FrameMeta read_frame_meta(vtkDataObject* d) {
  FrameMeta m;
  vtkFieldData* f = d ? d->GetFieldData() : nullptr;
  m.time = field(f, "TimeValue");
  m.step = std::llround(field(f, "step"));
  m.theta_deg = field(f, "theta_deg");
  m.mu = field(f, "mu");
  m.k_n = field(f, "k_n");
  m.h_nominal = field(f, "H");
  m.lx = field(f, "lx");
  m.ly = field(f, "ly");
  m.z_base = field(f, "z_base");
  return m;
}

vtkSmartPointer<vtkUnstructuredGrid> grains_dataset(const Snapshot& s, double h_nominal) {
  const Grains& g = s.grains;
  const vtkIdType n = vtkIdType(g.size());
  ContactCounts cc = s.contacts ? count_contacts(g.size(), *s.contacts) : ContactCounts{};
  if (!s.contacts) {
    cc.coordination.assign(g.size(), 0);
    cc.sliding.assign(g.size(), 0);
  }
  // Written in id order, so a grain keeps its place from one file to the next.
  std::vector<std::int32_t> order(g.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) { return g.id[a] < g.id[b]; });

  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(n);
  auto id = named<vtkTypeInt32Array>("id", 1, n);
  auto radius = named<vtkDoubleArray>("radius", 1, n);
  auto vel = named<vtkDoubleArray>("velocity", 3, n);
  auto ang = named<vtkDoubleArray>("angular_velocity", 3, n);
  auto coord = named<vtkTypeInt32Array>("coordination", 1, n);
  auto slid = named<vtkTypeInt32Array>("sliding_contacts", 1, n);
  auto frac = named<vtkDoubleArray>("sliding_fraction", 1, n);
  auto fixed = named<vtkUnsignedCharArray>("fixed", 1, n);
  auto state = named<vtkUnsignedCharArray>("sliding_state", 1, n);
  for (vtkIdType k = 0; k < n; ++k) {
    const std::int32_t i = order[k];
    pts->SetPoint(k, g.x[i].data());
    id->SetValue(k, g.id[i]);
    radius->SetValue(k, g.r[i]);
    vel->SetTypedTuple(k, g.v[i].data());
    ang->SetTypedTuple(k, g.w[i].data());
    const int z = cc.coordination[i], sl = cc.sliding[i];
    coord->SetValue(k, z);
    slid->SetValue(k, sl);
    frac->SetValue(k, z > 0 ? double(sl) / double(z) : 0.0);
    fixed->SetValue(k, g.fixed[i]);
    state->SetValue(k, g.fixed[i] ? kStateBase : z == 0 ? kStateNoContact : sl == 0 ? kStateSticking : kStateSliding);
  }
  // One vertex cell per grain, so ParaView shows the points without a filter.
  vtkNew<vtkIdTypeArray> conn;
  conn->SetNumberOfTuples(n);
  for (vtkIdType k = 0; k < n; ++k) conn->SetValue(k, k);
  vtkNew<vtkCellArray> cells;
  vtkNew<vtkIdTypeArray> offsets;
  offsets->SetNumberOfTuples(n + 1);
  for (vtkIdType k = 0; k <= n; ++k) offsets->SetValue(k, k);
  cells->SetData(offsets, conn);
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->SetPoints(pts);
  grid->SetCells(VTK_VERTEX, cells);
  vtkPointData* pd = grid->GetPointData();
  for (vtkDataArray* a : std::initializer_list<vtkDataArray*>{id, radius, vel, ang, coord, slid, frac, fixed, state})
    pd->AddArray(a);
  add_meta(grid, frame_meta(s, h_nominal));
  return grid;
}

vtkSmartPointer<vtkPolyData> contacts_dataset(const Snapshot& s, double h_nominal) {
  if (!s.contacts) throw std::logic_error("contacts_dataset: the snapshot has no contact records");
  const auto& cs = *s.contacts;
  const Grains& g = s.grains;
  const vtkIdType n = vtkIdType(cs.size());
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(2 * n);
  auto fn = named<vtkDoubleArray>("normal_force", 1, n);
  auto ft = named<vtkDoubleArray>("tangential_force", 1, n);
  auto mob = named<vtkDoubleArray>("mobilized_friction", 1, n);
  auto sl = named<vtkUnsignedCharArray>("sliding", 1, n);
  auto ov = named<vtkDoubleArray>("overlap", 1, n);
  auto id_i = named<vtkTypeInt32Array>("id_i", 1, n);
  auto id_j = named<vtkTypeInt32Array>("id_j", 1, n);
  auto per = named<vtkUnsignedCharArray>("periodic", 1, n);
  const double mu = s.model.mu;
  for (vtkIdType k = 0; k < n; ++k) {
    const ContactRecord& c = cs[k];
    const Vec3 xj = g.x[c.j] + Vec3(c.sx * s.box.lx, c.sy * s.box.ly, 0.0);
    pts->SetPoint(2 * k, g.x[c.i].data());
    pts->SetPoint(2 * k + 1, xj.data());
    const double t = c.ft.norm();
    fn->SetValue(k, c.fn);
    ft->SetValue(k, t);
    mob->SetValue(k, mu * std::abs(c.fn) > 0 ? t / (mu * std::abs(c.fn)) : 0.0);
    sl->SetValue(k, c.sliding ? 1 : 0);
    ov->SetValue(k, c.overlap);
    id_i->SetValue(k, g.id[c.i]);
    id_j->SetValue(k, g.id[c.j]);
    per->SetValue(k, (c.sx != 0 || c.sy != 0) ? 1 : 0);
  }
  vtkNew<vtkIdTypeArray> conn, offsets;
  conn->SetNumberOfTuples(2 * n);
  offsets->SetNumberOfTuples(n + 1);
  for (vtkIdType k = 0; k < 2 * n; ++k) conn->SetValue(k, k);
  for (vtkIdType k = 0; k <= n; ++k) offsets->SetValue(k, 2 * k);
  vtkNew<vtkCellArray> lines;
  lines->SetData(offsets, conn);
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(pts);
  poly->SetLines(lines);
  vtkCellData* cd = poly->GetCellData();
  for (vtkDataArray* a : std::initializer_list<vtkDataArray*>{fn, ft, mob, sl, ov, id_i, id_j, per}) cd->AddArray(a);
  add_meta(poly, frame_meta(s, h_nominal));
  return poly;
}

}  // namespace chute
