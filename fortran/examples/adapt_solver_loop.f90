! A "legacy solver" adaptation loop written against the tetmesh Fortran module (1-based ids,
! errors through the optional stat): 5 passes on the analytic solution
!   u(x) = tanh((|x - c| - r0) / eps),
! a shock-like layer on a sphere of radius r0 inside the ball mesh given on the command line.
! Each pass: evaluate u at the nodes (the "solve"), take the nodal size from u's analytic
! Hessian (h = sqrt(tol / lambda_max), tol shrinking each pass), build a nodal sizing, adapt,
! transfer the fields (u and a linear field) onto the new mesh, and check
!   - the interpolation error of u on the new mesh (L2 at tet centroids) falls pass to pass,
!   - the linear field is transferred exactly and u's transfer error stays bounded,
!   - no inverted tet (tetmesh_check, quality stats, report), tags kept, the boundary nodes on
!     the input's boundary (within hausd) and the volume kept.
!
! Usage: adapt_solver_loop ball.mesh
! Exit: stop 0 when every check passes, error stop 1 with a message otherwise.
program adapt_solver_loop
  use, intrinsic :: iso_c_binding
  use tetmesh
  implicit none

  integer, parameter :: npasses = 5
  real(c_double), parameter :: center(3) = [0.04_c_double, -0.03_c_double, 0.02_c_double]
  real(c_double), parameter :: r0 = 0.25_c_double, eps = 0.1_c_double
  real(c_double), parameter :: hmin = 0.04_c_double, hmax = 0.15_c_double
  real(c_double), parameter :: hausd = 0.005_c_double

  type(tetmesh_mesh) :: mesh, adapted, input
  type(tetmesh_sizing) :: sizing
  type(tetmesh_options) :: opts
  type(tetmesh_adapt_report) :: report
  type(tetmesh_quality_stats) :: q
  type(tetmesh_locator) :: input_locator
  real(c_double), allocatable :: xyz(:, :), new_xyz(:, :), h(:), fields(:, :), moved(:, :)
  real(c_double), allocatable :: dist(:)
  integer(c_int32_t), allocatable :: tets(:, :), tris(:, :), tags(:), input_tags(:), loc_tet(:)
  integer(c_int64_t) :: nnodes, nnew, tnew, ntri, n_outside, i
  real(c_double) :: volume0, area0, volume, err, prev_err, tol, max_transfer, exact(2), bad_linear
  character(len=512) :: path
  integer :: pass, ierr
  logical, allocatable :: on_boundary(:)

  pass = 0
  if (command_argument_count() < 1) error stop "usage: adapt_solver_loop ball.mesh"
  call get_command_argument(1, path)
  call tetmesh_read(input, trim(path))
  call tetmesh_clone(input, mesh)
  call tetmesh_set_index_base(mesh, 1)
  call tetmesh_locator_create(input, input_locator)
  call mesh_arrays(input, xyz, tets)
  volume0 = mesh_volume(xyz, tets)
  call boundary_arrays(input, tris, input_tags)
  area0 = surface_area(xyz, tris)

  call tetmesh_options_create(opts)
  call tetmesh_options_set_real(opts, "hgrad", 1.5_c_double)
  call tetmesh_options_set_real(opts, "hmin", hmin)
  call tetmesh_options_set_real(opts, "hmax", hmax)
  call tetmesh_options_set_real(opts, "hausd", hausd)
  call tetmesh_options_set_int(opts, "adapt_passes", 6)

  call mesh_arrays(mesh, xyz, tets)
  prev_err = interpolation_error(xyz, tets)
  write (*, '(a, i0, a, es10.3)') "pass 0: ", size(tets, 2), " tets, L2 interpolation error ", &
    prev_err
  tol = 0.6_c_double
  do pass = 1, npasses
    ! The solver's error estimator: the size that equidistributes |H| h^2 = tol.
    nnodes = size(xyz, 2, kind=c_int64_t)
    allocate(h(nnodes), fields(2, nnodes))
    do i = 1, nnodes
      h(i) = min(hmax, max(hmin, sqrt(tol / max(hessian_max_eigen(xyz(:, i)), 1e-12_c_double))))
      fields(1, i) = solution(xyz(:, i))
      fields(2, i) = linear(xyz(:, i))
    end do
    call tetmesh_sizing_create_nodal(sizing, mesh, h, opts, stat=ierr)
    call require_status(ierr == TETMESH_OK, "nodal sizing")
    call tetmesh_adapt(mesh, sizing, adapted, opts, report, stat=ierr)
    call require_status(ierr == TETMESH_OK .or. ierr == TETMESH_STOPPED_EARLY, "adapt")

    ! ---- invariants of the adapted mesh ----
    call tetmesh_check(adapted, stat=ierr)
    call require_status(ierr == TETMESH_OK, "check")
    call tetmesh_quality(adapted, q)
    call require(q%inverted == 0 .and. report%inverted_after == 0, "inverted tets after adapt")
    call tetmesh_get_sizes(adapted, nnew, tnew)
    call require(report%tets_after == tnew .and. report%nodes_after == nnew, &
                 "report counts differ from the handle")
    call mesh_arrays(adapted, new_xyz, tets)
    volume = mesh_volume(new_xyz, tets)
    ! A surface kept within hausd moves the volume by at most hausd * area.
    call require(abs(volume - volume0) <= hausd * area0, "volume not kept")
    call boundary_arrays(adapted, tris, tags)
    call require(size(tris, 2) > 0, "no boundary triangles")
    call require(all(tags == input_tags(1)), "boundary tag changed")
    ! Every boundary node on the input's boundary: located on the input mesh, within hausd.
    allocate(on_boundary(nnew))
    on_boundary = .false.
    do i = 1, size(tris, 2, kind=c_int64_t)
      on_boundary(tris(:, i)) = .true.
    end do
    ntri = count(on_boundary, kind=c_int64_t)
    moved = reshape(pack(new_xyz, spread(on_boundary, 1, 3)), [3_c_int64_t, ntri])
    allocate(loc_tet(ntri), dist(ntri))
    call tetmesh_locate(input_locator, ntri, moved, loc_tet, distance=dist)
    call require(maxval(dist) <= hausd, "a boundary node left the input boundary")
    call require(all(abs(norm2(moved, 1) - maxval(norm2(xyz, 1))) <= 2e-2_c_double), &
                 "a boundary node is off the ball's surface")

    ! ---- field transfer: the linear field exactly, u within the old mesh's error ----
    deallocate(h)
    allocate(h(2 * nnew))
    call transfer(fields, nnew, h, n_outside)
    bad_linear = 0
    max_transfer = 0
    do i = 1, nnew
      exact = [solution(new_xyz(:, i)), linear(new_xyz(:, i))]
      bad_linear = max(bad_linear, abs(h(2 * i) - exact(2)))
      max_transfer = max(max_transfer, abs(h(2 * i - 1) - exact(1)))
    end do
    call require(bad_linear <= 1e-9_c_double, "linear field not transferred exactly")
    call require(max_transfer <= 0.5_c_double, "transferred u far from the solution")

    ! ---- the new mesh carries u better ----
    err = interpolation_error(new_xyz, tets)
    write (*, '(a, i0, a, i0, a, es10.3, a, es10.3, a, es10.3, a, f6.3, a, f6.3, a, i0)') "pass ", pass, &
      ": ", tnew, " tets, L2 interpolation error ", err, ", transfer max error ", &
      max_transfer, ", volume change ", (volume - volume0) / volume0, ", max WCN ", &
      report%max_wcn_after, ", L within ", report%after%within, &
      ", outside ", n_outside
    call require(err < prev_err, "interpolation error did not fall")
    prev_err = err

    call tetmesh_sizing_destroy(sizing)
    call tetmesh_destroy(mesh)
    mesh = adapted
    xyz = new_xyz
    deallocate(h, fields, on_boundary, loc_tet, dist)
    tol = tol * 0.85_c_double
  end do

  call tetmesh_destroy(mesh)
  call tetmesh_destroy(input)
  call tetmesh_locator_destroy(input_locator)
  call tetmesh_options_destroy(opts)
  ! Variables of a main program are saved: free them, or a leak checker reports them.
  deallocate(xyz, new_xyz, tets, tris, tags, input_tags, moved)
  write (*, '(a)') "adapt_solver_loop: ok"

contains

  subroutine require(ok, message)
    logical, intent(in) :: ok
    character(len=*), intent(in) :: message
    if (.not. ok) then
      write (*, '(a, i0, a, a)') "adapt_solver_loop: pass ", pass, ": ", message
      error stop 1
    end if
  end subroutine require

  ! A failed library call: its message, fetched only then.
  subroutine require_status(ok, call_name)
    logical, intent(in) :: ok
    character(len=*), intent(in) :: call_name
    if (.not. ok) call require(.false., call_name//": "//tetmesh_last_error())
  end subroutine require_status

  pure function solution(x) result(u)
    real(c_double), intent(in) :: x(3)
    real(c_double) :: u
    u = tanh((norm2(x - center) - r0) / eps)
  end function solution

  pure function linear(x) result(v)
    real(c_double), intent(in) :: x(3)
    real(c_double) :: v
    v = 1.5_c_double * x(1) - 2 * x(2) + 0.25_c_double * x(3) + 3
  end function linear

  ! u = f(r) with r = |x - c|: H = f'' n n^T + (f' / r)(I - n n^T), eigenvalues |f''| (radial)
  ! and |f'| / r (twice, tangential).
  pure function hessian_max_eigen(x) result(lambda)
    real(c_double), intent(in) :: x(3)
    real(c_double) :: lambda, r, t, d1, d2
    r = max(norm2(x - center), 1e-6_c_double)
    t = tanh((r - r0) / eps)
    d1 = (1 - t * t) / eps
    d2 = -2 * t * (1 - t * t) / (eps * eps)
    lambda = max(abs(d2), d1 / r)
  end function hessian_max_eigen

  ! L2 norm of u - (its P1 interpolant), by a 4-point rule per tet (points at barycentric
  ! (a, b, b, b) with a = 0.5854..., plus the centroid).
  function interpolation_error(x, t) result(e)
    real(c_double), intent(in) :: x(:, :)
    integer(c_int32_t), intent(in) :: t(:, :)
    real(c_double) :: e, vol, un(4), p(3), bary(4)
    real(c_double), parameter :: a = 0.5854101966249685_c_double, b = 0.1381966011250105_c_double
    real(c_double), parameter :: rule(4, 5) = reshape([a, b, b, b, b, a, b, b, b, b, a, b, &
                                                       b, b, b, a, 0.25_c_double, 0.25_c_double, &
                                                       0.25_c_double, 0.25_c_double], [4, 5])
    integer :: k, j, m
    e = 0
    do k = 1, size(t, 2)
      do j = 1, 4
        un(j) = solution(x(:, t(j, k)))
      end do
      vol = tet_volume(x(:, t(1, k)), x(:, t(2, k)), x(:, t(3, k)), x(:, t(4, k)))
      do m = 1, 5
        bary = rule(:, m)
        p = matmul(x(:, t(:, k)), bary)
        e = e + vol / 5 * (solution(p) - dot_product(bary, un))**2
      end do
    end do
    e = sqrt(e)
  end function interpolation_error

  pure function tet_volume(a, b, c, d) result(v)
    real(c_double), intent(in) :: a(3), b(3), c(3), d(3)
    real(c_double) :: v, u(3), w(3), z(3)
    u = b - a
    w = c - a
    z = d - a
    v = (u(1) * (w(2) * z(3) - w(3) * z(2)) - u(2) * (w(1) * z(3) - w(3) * z(1)) &
         + u(3) * (w(1) * z(2) - w(2) * z(1))) / 6
  end function tet_volume

  function surface_area(x, tri) result(area)
    real(c_double), intent(in) :: x(:, :)
    integer(c_int32_t), intent(in) :: tri(:, :)
    real(c_double) :: area, u(3), w(3)
    integer :: k
    area = 0
    do k = 1, size(tri, 2)
      u = x(:, tri(2, k)) - x(:, tri(1, k))
      w = x(:, tri(3, k)) - x(:, tri(1, k))
      area = area + norm2([u(2) * w(3) - u(3) * w(2), u(3) * w(1) - u(1) * w(3), &
                           u(1) * w(2) - u(2) * w(1)]) / 2
    end do
  end function surface_area

  function mesh_volume(x, t) result(v)
    real(c_double), intent(in) :: x(:, :)
    integer(c_int32_t), intent(in) :: t(:, :)
    real(c_double) :: v
    integer :: k
    v = 0
    do k = 1, size(t, 2)
      v = v + tet_volume(x(:, t(1, k)), x(:, t(2, k)), x(:, t(3, k)), x(:, t(4, k)))
    end do
  end function mesh_volume

  subroutine mesh_arrays(m, x, t)
    type(tetmesh_mesh), intent(in) :: m
    real(c_double), allocatable, intent(inout) :: x(:, :)
    integer(c_int32_t), allocatable, intent(inout) :: t(:, :)
    integer(c_int64_t) :: nn, nt
    call tetmesh_get_sizes(m, nn, nt)
    if (allocated(x)) deallocate(x)
    if (allocated(t)) deallocate(t)
    allocate(x(3, nn), t(4, nt))
    call tetmesh_get_nodes(m, x)
    call tetmesh_get_tets(m, t)
  end subroutine mesh_arrays

  subroutine boundary_arrays(m, tri, tag)
    type(tetmesh_mesh), intent(in) :: m
    integer(c_int32_t), allocatable, intent(inout) :: tri(:, :), tag(:)
    integer(c_int64_t) :: nb
    call tetmesh_get_boundary_sizes(m, nb)
    if (allocated(tri)) deallocate(tri)
    if (allocated(tag)) deallocate(tag)
    allocate(tri(3, nb), tag(nb))
    call tetmesh_get_boundary(m, tri, tag)
  end subroutine boundary_arrays

  ! The two nodal fields of the old mesh onto the adapted one (dst holds 2 values a node).
  subroutine transfer(src, n, dst, outside)
    real(c_double), intent(in) :: src(:, :)
    integer(c_int64_t), intent(in) :: n
    real(c_double), intent(inout), target, contiguous :: dst(:)
    integer(c_int64_t), intent(out) :: outside
    real(c_double), pointer :: dst2(:, :)
    dst2(1:2, 1:n) => dst
    call tetmesh_transfer_nodal(mesh, adapted, src, dst2, outside, stat=ierr)
    call require_status(ierr == TETMESH_OK, "transfer")
  end subroutine transfer

end program adapt_solver_loop
