! Module tetmesh_sizing_calls of the Fortran bindings (module tetmesh re-exports it): sizing fields,
! adaptation to them, and mesh generation from a closed surface.
! The conventions of every wrapper are in tetmesh.f90.
module tetmesh_sizing_calls
  use, intrinsic :: iso_c_binding
  use tetmesh_c
  use tetmesh_base
  implicit none
  private

  public :: tetmesh_sizing_create_uniform, tetmesh_sizing_create_surface
  public :: tetmesh_sizing_create_vdb, tetmesh_sizing_write_vdb, tetmesh_sizing_evaluate
  public :: tetmesh_sizing_destroy, tetmesh_adapt, tetmesh_get_node_origin
  public :: tetmesh_get_tet_origin, tetmesh_size_conformity, tetmesh_sizing_create_nodal
  public :: tetmesh_sizing_create_nodal_sol, tetmesh_sizing_create_callback, tetmesh_generate
  public :: tetmesh_generate_file, tetmesh_sizing_create_surface_file, tetmesh_surface_wcn_bound

contains

  ! ---- sizing fields (hmin, hmax, hgrad through an optional option set) ----

  subroutine tetmesh_sizing_create_uniform(sizing, h, params, stat)
    type(tetmesh_sizing), intent(out) :: sizing
    real(c_double), intent(in) :: h
    type(tetmesh_options), intent(in), optional :: params
    integer, intent(out), optional :: stat
    call finish(c_sizing_create_uniform(h, params_handle(params), sizing%handle), stat)
  end subroutine tetmesh_sizing_create_uniform

  ! The default field of a closed surface; tri holds node ids in base 1.
  subroutine tetmesh_sizing_create_surface(sizing, nnodes, xyz, ntri, tri, params, stat)
    type(tetmesh_sizing), intent(out) :: sizing
    integer(c_int64_t), intent(in) :: nnodes, ntri
    real(c_double), intent(in) :: xyz(3, *)
    integer(c_int32_t), intent(in) :: tri(3, *)
    type(tetmesh_options), intent(in), optional :: params
    integer, intent(out), optional :: stat
    call finish(c_sizing_create_surface(1_c_int, nnodes, xyz, ntri, tri, params_handle(params), &
                                        sizing%handle), stat)
  end subroutine tetmesh_sizing_create_surface

  ! A .vdb file holding a float grid named "size".
  subroutine tetmesh_sizing_create_vdb(sizing, path, params, stat)
    type(tetmesh_sizing), intent(out) :: sizing
    character(len=*), intent(in) :: path
    type(tetmesh_options), intent(in), optional :: params
    integer, intent(out), optional :: stat
    call finish(c_sizing_create_vdb(c_str(path), params_handle(params), sizing%handle), stat)
  end subroutine tetmesh_sizing_create_vdb

  subroutine tetmesh_sizing_write_vdb(sizing, path, stat)
    type(tetmesh_sizing), intent(in) :: sizing
    character(len=*), intent(in) :: path
    integer, intent(out), optional :: stat
    call finish(c_sizing_write_vdb(sizing%handle, c_str(path)), stat)
  end subroutine tetmesh_sizing_write_vdb

  ! h(i) = h at point xyz(:, i), i = 1..n.
  subroutine tetmesh_sizing_evaluate(sizing, n, xyz, h, stat)
    type(tetmesh_sizing), intent(in) :: sizing
    integer(c_int64_t), intent(in) :: n
    real(c_double), intent(in) :: xyz(3, *)
    real(c_double), intent(inout) :: h(*)
    integer, intent(out), optional :: stat
    call finish(c_sizing_evaluate(sizing%handle, n, xyz, h), stat)
  end subroutine tetmesh_sizing_evaluate

  subroutine tetmesh_sizing_destroy(sizing, stat)
    type(tetmesh_sizing), intent(inout) :: sizing
    integer, intent(out), optional :: stat
    call c_sizing_destroy(sizing%handle)
    sizing%handle = c_null_ptr
    call finish(TETMESH_OK, stat)
  end subroutine tetmesh_sizing_destroy

  ! ---- adaptation to a sizing field ----

  ! adapted = mesh adapted to sizing (a new handle; mesh is unchanged). Without stat, a
  ! stop before convergence (TETMESH_STOPPED_EARLY) or a cancel is not an error.
  subroutine tetmesh_adapt(mesh, sizing, adapted, options, report, progress, user_data, stat)
    type(tetmesh_mesh), intent(in) :: mesh
    type(tetmesh_sizing), intent(in) :: sizing
    type(tetmesh_mesh), intent(out) :: adapted
    type(tetmesh_options), intent(in), optional :: options
    type(tetmesh_adapt_report), intent(out), optional, target :: report
    procedure(tetmesh_progress_callback), optional :: progress
    type(c_ptr), intent(in), optional :: user_data
    integer, intent(out), optional :: stat
    type(c_ptr) :: options_ptr, report_ptr, data_ptr
    type(c_funptr) :: progress_ptr
    integer(c_int) :: status

    options_ptr = c_null_ptr
    report_ptr = c_null_ptr
    progress_ptr = c_null_funptr
    data_ptr = c_null_ptr
    if (present(options)) options_ptr = options%handle
    if (present(report)) then
      report%struct_size = c_sizeof(report)
      report_ptr = c_loc(report)
    end if
    if (present(progress)) progress_ptr = c_funloc(progress)
    if (present(user_data)) data_ptr = user_data
    status = c_adapt(mesh%handle, sizing%handle, options_ptr, report_ptr, progress_ptr, &
                     data_ptr, adapted%handle)
    if ((status == TETMESH_CANCELLED .or. status == TETMESH_STOPPED_EARLY) &
        .and. .not. present(stat)) status = TETMESH_OK
    call finish(status, stat)
  end subroutine tetmesh_adapt

  ! origin(i) = the input node of node i (base 1), or -1 for a new node; size(origin) is the
  ! capacity.
  subroutine tetmesh_get_node_origin(mesh, origin, stat)
    type(tetmesh_mesh), intent(in) :: mesh
    integer(c_int64_t), intent(inout), contiguous :: origin(:)
    integer, intent(out), optional :: stat
    call finish(c_get_node_origin(mesh%handle, size(origin, kind=c_int64_t), origin), stat)
  end subroutine tetmesh_get_node_origin

  ! origin(t) = the input tet of tet t (base 1), or -1 for a tet made by the adaptation.
  subroutine tetmesh_get_tet_origin(mesh, origin, stat)
    type(tetmesh_mesh), intent(in) :: mesh
    integer(c_int64_t), intent(inout), contiguous :: origin(:)
    integer, intent(out), optional :: stat
    call finish(c_get_tet_origin(mesh%handle, size(origin, kind=c_int64_t), origin), stat)
  end subroutine tetmesh_get_tet_origin

  subroutine tetmesh_size_conformity(mesh, sizing, stats, stat)
    type(tetmesh_mesh), intent(in) :: mesh
    type(tetmesh_sizing), intent(in) :: sizing
    type(tetmesh_ratio_stats), intent(out) :: stats
    integer, intent(out), optional :: stat
    call finish(c_size_conformity(mesh%handle, sizing%handle, stats), stat)
  end subroutine tetmesh_size_conformity

  ! A size per node of mesh (size(h) must be its node count), interpolated, graded.
  subroutine tetmesh_sizing_create_nodal(sizing, mesh, h, params, stat)
    type(tetmesh_sizing), intent(out) :: sizing
    type(tetmesh_mesh), intent(in) :: mesh
    real(c_double), intent(in), contiguous :: h(:)
    type(tetmesh_options), intent(in), optional :: params
    integer, intent(out), optional :: stat
    call finish(c_sizing_create_nodal(mesh%handle, size(h, kind=c_int64_t), h, &
                                      params_handle(params), sizing%handle), stat)
  end subroutine tetmesh_sizing_create_nodal

  ! The nodal sizes of a Medit .sol file (first field scalar, one value per node of mesh).
  subroutine tetmesh_sizing_create_nodal_sol(sizing, mesh, path, params, stat)
    type(tetmesh_sizing), intent(out) :: sizing
    type(tetmesh_mesh), intent(in) :: mesh
    character(len=*), intent(in) :: path
    type(tetmesh_options), intent(in), optional :: params
    integer, intent(out), optional :: stat
    call finish(c_sizing_create_nodal_sol(mesh%handle, c_str(path), params_handle(params), &
                                          sizing%handle), stat)
  end subroutine tetmesh_sizing_create_nodal_sol

  ! A field that calls fn(n, xyz, h, user_data) (bind(C), see tetmesh_size_callback).
  subroutine tetmesh_sizing_create_callback(sizing, fn, user_data, params, stat)
    type(tetmesh_sizing), intent(out) :: sizing
    procedure(tetmesh_size_callback) :: fn
    type(c_ptr), intent(in), optional :: user_data
    type(tetmesh_options), intent(in), optional :: params
    integer, intent(out), optional :: stat
    type(c_ptr) :: data_ptr
    data_ptr = c_null_ptr
    if (present(user_data)) data_ptr = user_data
    call finish(c_sizing_create_callback(c_funloc(fn), data_ptr, params_handle(params), &
                                         sizing%handle), stat)
  end subroutine tetmesh_sizing_create_callback

  ! ---- mesh generation from a closed surface ----

  subroutine generate_args(sizing, options, report, progress, user_data, sizing_ptr, &
                           options_ptr, report_ptr, progress_ptr, data_ptr)
    type(tetmesh_sizing), intent(in), optional :: sizing
    type(tetmesh_options), intent(in), optional :: options
    type(tetmesh_generate_report), intent(inout), optional, target :: report
    procedure(tetmesh_progress_callback), optional :: progress
    type(c_ptr), intent(in), optional :: user_data
    type(c_ptr), intent(out) :: sizing_ptr, options_ptr, report_ptr, data_ptr
    type(c_funptr), intent(out) :: progress_ptr

    sizing_ptr = c_null_ptr
    options_ptr = c_null_ptr
    report_ptr = c_null_ptr
    progress_ptr = c_null_funptr
    data_ptr = c_null_ptr
    if (present(sizing)) sizing_ptr = sizing%handle
    if (present(options)) options_ptr = options%handle
    if (present(report)) then
      report%struct_size = c_sizeof(report)  ! the library fills only what fits
      report_ptr = c_loc(report)
    end if
    if (present(progress)) progress_ptr = c_funloc(progress)
    if (present(user_data)) data_ptr = user_data
  end subroutine generate_args

  ! Volume mesh of a closed surface: nv nodes xyz(3, nv), ntri triangles tri(3, ntri) in base
  ! 1, tags optional (default 0); sizing optional (default: the surface's own field built
  ! with the options' hmin, hmax, hgrad). The mesh has index base 1. A bad surface gives
  ! TETMESH_ERROR_INVALID_MESH naming the triangles; a cancel by progress gives
  ! TETMESH_CANCELLED and no mesh (pass stat to tell it from an error).
  subroutine tetmesh_generate(mesh, nv, xyz, ntri, tri, tags, sizing, options, report, &
                              progress, user_data, stat)
    type(tetmesh_mesh), intent(out) :: mesh
    integer(c_int64_t), intent(in) :: nv, ntri
    real(c_double), intent(in) :: xyz(3, *)
    integer(c_int32_t), intent(in) :: tri(3, *)
    integer(c_int32_t), intent(in), optional, target :: tags(*)
    type(tetmesh_sizing), intent(in), optional :: sizing
    type(tetmesh_options), intent(in), optional :: options
    type(tetmesh_generate_report), intent(out), optional, target :: report
    procedure(tetmesh_progress_callback), optional :: progress
    type(c_ptr), intent(in), optional :: user_data
    integer, intent(out), optional :: stat
    type(c_ptr) :: tags_ptr, sizing_ptr, options_ptr, report_ptr, data_ptr
    type(c_funptr) :: progress_ptr

    tags_ptr = c_null_ptr
    if (present(tags)) tags_ptr = c_loc(tags(1))
    call generate_args(sizing, options, report, progress, user_data, sizing_ptr, options_ptr, &
                       report_ptr, progress_ptr, data_ptr)
    call finish(c_generate(1_c_int, nv, xyz, ntri, tri, tags_ptr, sizing_ptr, options_ptr, &
                           report_ptr, progress_ptr, data_ptr, mesh%handle), stat)
  end subroutine tetmesh_generate

  ! The same from a surface file (.off .stl .obj .mesh) and an optional .tags file; the mesh
  ! has index base 1.
  subroutine tetmesh_generate_file(mesh, surface_path, tags_path, sizing, options, report, &
                                   progress, user_data, stat)
    type(tetmesh_mesh), intent(out) :: mesh
    character(len=*), intent(in) :: surface_path
    character(len=*), intent(in), optional :: tags_path
    type(tetmesh_sizing), intent(in), optional :: sizing
    type(tetmesh_options), intent(in), optional :: options
    type(tetmesh_generate_report), intent(out), optional, target :: report
    procedure(tetmesh_progress_callback), optional :: progress
    type(c_ptr), intent(in), optional :: user_data
    integer, intent(out), optional :: stat
    type(c_ptr) :: tags_ptr, sizing_ptr, options_ptr, report_ptr, data_ptr
    type(c_funptr) :: progress_ptr
    character(kind=c_char, len=:), allocatable, target :: tags_c
    integer(c_int) :: status

    tags_ptr = c_null_ptr
    if (present(tags_path)) then
      tags_c = c_str(tags_path)
      tags_ptr = c_loc(tags_c)
    end if
    call generate_args(sizing, options, report, progress, user_data, sizing_ptr, options_ptr, &
                       report_ptr, progress_ptr, data_ptr)
    status = c_generate_file(c_str(surface_path), tags_ptr, sizing_ptr, options_ptr, report_ptr, &
                             progress_ptr, data_ptr, mesh%handle)
    call adopt_base_1(mesh%handle, status)
    call finish(status, stat)
  end subroutine tetmesh_generate_file

  ! The default sizing field of a surface file (the one tetmesh_generate_file uses).
  subroutine tetmesh_sizing_create_surface_file(sizing, surface_path, params, stat)
    type(tetmesh_sizing), intent(out) :: sizing
    character(len=*), intent(in) :: surface_path
    type(tetmesh_options), intent(in), optional :: params
    integer, intent(out), optional :: stat
    call finish(c_sizing_create_surface_file(c_str(surface_path), params_handle(params), &
                                             sizing%handle), stat)
  end subroutine tetmesh_sizing_create_surface_file

  ! The surface's lower bound on the max WCN of any mesh keeping it (tri in base 1);
  ! worst_triangle (optional) gets the triangle attaining it, base 1.
  subroutine tetmesh_surface_wcn_bound(nv, xyz, ntri, tri, bound, worst_triangle, stat)
    integer(c_int64_t), intent(in) :: nv, ntri
    real(c_double), intent(in) :: xyz(3, *)
    integer(c_int32_t), intent(in) :: tri(3, *)
    real(c_double), intent(out) :: bound
    integer(c_int64_t), intent(out), optional :: worst_triangle
    integer, intent(out), optional :: stat
    integer(c_int64_t) :: worst

    worst = -1
    call finish(c_surface_wcn_bound(1_c_int, nv, xyz, ntri, tri, bound, worst), stat)
    if (present(worst_triangle)) worst_triangle = worst
  end subroutine tetmesh_surface_wcn_bound


end module tetmesh_sizing_calls
